#pragma once
// Eigenpairs kept on disk between runs, content-addressed by the matrices and the
// request, so a second run of the same bridges skips the eigensolver. See
// docs/mode-cache.md.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace vbi::fem {

/// The stored part of a modal solution: what the eigensolver returned.
struct CachedPairs {
  Eigen::VectorXd values;   ///< eigenvalues lambda (rad^2/s^2), ascending
  Eigen::MatrixXd vectors;  ///< reduced DOFs x modes, M-normalised
};

class ModeCache {
 public:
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

  /// The entry for `key`, or nothing when absent. An entry that fails its checks
  /// (size, header, key, checksum) is reported with a warning and treated as absent.
  std::optional<CachedPairs> load(const std::string& key) const;
  /// Stores the entry under a temporary name and renames it into place, so readers
  /// never see a partial file and two runs storing the same key at once are safe.
  /// A failure to write is a warning, not an error: the cache is an optimisation.
  void store(const std::string& key, const CachedPairs& pairs) const;
  /// The file of `key` (for tests and messages).
  std::filesystem::path path_of(const std::string& key) const;

 private:
  std::filesystem::path dir_;
};

}  // namespace vbi::fem
