#pragma once
// Modal results kept on disk between runs, content-addressed by the matrices and the
// request, so a second run of the same bridges skips the eigensolver and the
// post-processing, and reads only the mode-shape rows it needs. See docs/mode-cache.md.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vbi::fem {

class ModeRows;

/// The per-mode part of a stored modal result: small next to the shapes.
struct ModeTable {
  Eigen::VectorXd values;          ///< eigenvalues lambda (rad^2/s^2), ascending
  Eigen::MatrixXd effective_mass;  ///< modes x 6 (ModalResult::effective_mass)
  Eigen::Vector3d total_mass = Eigen::Vector3d::Zero();
  Eigen::VectorXd max_translation;  ///< per mode (ModalResult::max_translation)
  std::vector<std::int32_t>
      dominant;  ///< per mode: 0 longitudinal, 1 lateral, 2 vertical, 3 torsional
};

class ModeCache {
 public:
  /// An entry opened for reading: its header and mode table are checked; the shapes are
  /// read on request, block by block, each block checked against its own checksum.
  class Entry {
   public:
    Entry(Entry&&) noexcept;
    Entry& operator=(Entry&&) noexcept;
    ~Entry();
    const ModeTable& table() const { return table_; }
    int full_dofs() const { return full_dofs_; }
    int reduced_dofs() const { return reduced_dofs_; }
    int modes() const { return static_cast<int>(table_.values.size()); }
    /// Reads the rows of `dofs` (full DOF indices, any order, no repeats) of the first
    /// `modes` modes into a modes x dofs.size() matrix, column k for dofs[k]. Only the
    /// blocks holding them are read. False, with a warning, when a block fails its check.
    bool read_rows(const std::vector<int>& dofs, int modes, Eigen::MatrixXd& out);
    /// The same rows as `out`, a view of the entry's file mapped read-only in place (no
    /// copy), which `out` and its copies keep mapped: out.column[dof] is dof itself for
    /// the DOFs asked for, -1 for the others. Only the blocks holding them are checked
    /// (each once per entry). Where the file cannot be mapped the rows are read as by
    /// read_rows and owned. False, with a warning, when a block fails its check.
    bool map_rows(const std::vector<int>& dofs, int modes, ModeRows& out);

   private:
    friend class ModeCache;
    struct File;  // the open file and, once asked for, its mapping
    Entry() = default;
    /// Whether shape block `block`, whose values start at `data`, matches its checksum;
    /// warns when it does not.
    bool block_sound(int block, const double* data) const;
    std::filesystem::path path_;
    std::shared_ptr<File> file_;
    std::vector<bool> checked_;  ///< per block: its checksum matched in the mapping
    ModeTable table_;
    int full_dofs_ = 0, reduced_dofs_ = 0, block_dofs_ = 0;
    std::vector<std::uint64_t> block_sums_;
    std::uint64_t shapes_offset_ = 0;
  };

  /// Entries live in `dir` (created on the first store).
  explicit ModeCache(std::filesystem::path dir);
  /// $XDG_CACHE_HOME/vbi, or ~/.cache/vbi; empty when neither is known.
  static std::filesystem::path default_dir();
  const std::filesystem::path& dir() const { return dir_; }

  /// Key of an eigen-solve: a 128-bit hash of K and M (size, pattern and values), of
  /// the request (`request` carries every parameter the solver is given) and of the
  /// format version, as 32 hex digits.
  static std::string key(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M,
                         const std::string& request);

  /// The entry for `key`, or nothing when absent. An entry that fails its checks (size,
  /// header, key, table checksum) is reported with a warning and treated as absent.
  std::optional<Entry> open(const std::string& key) const;
  /// Stores the table and the full-DOF shapes (full DOFs x modes, as ModalResult's
  /// `shapes_full`) of a model with `reduced_dofs` free DOFs under a temporary name and
  /// renames it into place, so readers never see a partial file and two runs storing the
  /// same key at once are safe. A failure to write is a warning, not an error: the cache
  /// is an optimisation.
  void store(const std::string& key, const ModeTable& table, const Eigen::MatrixXd& shapes_full,
             int reduced_dofs) const;
  /// Full-DOF shape rows made on demand, for a store that never holds the full shapes
  /// (225 MB on the arch): `rows(d0, d1, block)` writes rows d0 .. d1 - 1 of every mode
  /// DOF-major, block[(d - d0) * modes + k].
  struct ShapeSource {
    Eigen::Index full_dofs = 0, modes = 0;
    std::function<void(Eigen::Index d0, Eigen::Index d1, double* block)> rows;
  };
  /// As store() above, with the shapes from `shapes`.
  void store(const std::string& key, const ModeTable& table, const ShapeSource& shapes,
             int reduced_dofs) const;
  /// The file of `key` (for tests and messages).
  std::filesystem::path path_of(const std::string& key) const;
  /// Full DOFs per checksummed block of a stored entry (for tests).
  static int block_dofs();

  /// Format 1 held the raw eigenpairs (values, reduced DOFs x modes vectors) under a key
  /// that hashed version 1. A format-2 miss looks for such an entry and converts it (the
  /// same post-processing a fresh solve gets), so an older cache stays warm.
  struct Format1Pairs {
    Eigen::VectorXd values;
    Eigen::MatrixXd vectors;
  };
  static std::string format1_key(const Eigen::SparseMatrix<double>& K,
                                 const Eigen::SparseMatrix<double>& M, const std::string& request);
  /// The format-1 entry of `key`, or nothing (absent; a damaged one with a warning).
  std::optional<Format1Pairs> load_format1(const std::string& key) const;
  /// Writes a format-1 entry, as vbi 1 did (for the conversion's tests).
  void store_format1(const std::string& key, const Format1Pairs& pairs) const;

 private:
  std::filesystem::path dir_;
};

}  // namespace vbi::fem
