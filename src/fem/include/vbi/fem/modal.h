#pragma once
// Natural modes by shift-invert Lanczos (Spectra) on a CHOLMOD factorization.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "vbi/fem/assembly.h"
#include "vbi/fem/interpolation.h"

namespace vbi::fem {

/// Mode shapes of some full DOFs, DOF-major: the values of one DOF over every mode are
/// contiguous, which is how the coupled step reads them (one row per tyre-path DOF).
/// The values are either owned or a read-only view of a mode-cache entry mapped from disk
/// (ModeCache::Entry::map_rows); copies share them, and the storage lives as long as the
/// last copy does.
class ModeRows {
 public:
  /// modes x columns, column-major with a column stride of at least `modes`.
  using View = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

  std::vector<int> column;  ///< per full DOF: its column of by_dof(), or -1 when not kept
  /// The `column` table of rows stored in the order of `dofs` (column k for dofs[k]) in a
  /// model of `full_dofs` DOFs; throws vbi::Error for a DOF outside it.
  static std::vector<int> columns_in_order(int full_dofs, const std::vector<int>& dofs);

  /// Takes `values` (modes x columns) over.
  void own(Eigen::MatrixXd values);
  /// Views `modes` x `columns` doubles at `data`, `stride` doubles from one column to the
  /// next, kept valid by `owner` (which copies of these rows share).
  void view(std::shared_ptr<const void> owner, const double* data, Eigen::Index modes,
            Eigen::Index columns, Eigen::Index stride);
  View by_dof() const { return View(data_, modes_, columns_, Eigen::OuterStride<>(stride_)); }
  Eigen::Index modes() const { return modes_; }
  /// The first `count` modes (clamped to modes()), sharing the storage: no copy.
  ModeRows leading(Eigen::Index count) const;
  /// The first `count` modes of the kept DOFs only, copied into storage of their own (so
  /// the rest of a large storage can go).
  ModeRows compact(Eigen::Index count) const;

  bool has(int dof) const {
    return dof >= 0 && dof < static_cast<int>(column.size()) &&
           column[static_cast<std::size_t>(dof)] >= 0;
  }
  /// Every full DOF kept (full displacements can be formed).
  bool complete() const;

 private:
  std::shared_ptr<const void> owner_;
  const double* data_ = nullptr;
  Eigen::Index modes_ = 0, columns_ = 0, stride_ = 1;
};

/// Which shapes a modal analysis returns.
struct ShapeSelection {
  /// true: `shapes` and `shapes_full` (every DOF, mode-major). false: only `rows`, for the
  /// full DOFs in `dofs`; the reduced and full matrices stay empty (issue 11: a run keeps
  /// only the rows it reads).
  bool matrices = true;
  std::vector<int> dofs;  ///< full DOF indices, for matrices = false
};

struct ModalRequest {
  int count = 10;                 ///< lowest `count` modes (>= 1) ...
  double max_frequency_hz = 0.0;  ///< ... or, if > 0, all modes below this (count is then a cap)
  ShapeSelection shapes;          ///< what shapes to return (the eigenproblem is the same)
};

struct ModalResult {
  Eigen::VectorXd omega;         ///< rad/s, ascending
  Eigen::VectorXd frequency_hz;  ///< omega / 2 pi
  Eigen::MatrixXd shapes;        ///< reduced DOFs x modes, mass-normalised (phi^T M phi = 1)
  Eigen::MatrixXd shapes_full;   ///< full DOFs x modes (T * shapes)
  ModeRows rows;                 ///< the selected full DOFs' rows, when asked for instead
  /// Effective modal mass (kg; kg m^2 for RX..RZ) per mode and global direction X, Y, Z,
  /// RX, RY, RZ; rotations are rigid rotations about axes through the node centroid.
  Eigen::MatrixXd effective_mass;  ///< modes x 6
  Eigen::Vector3d total_mass;      ///< kg, translational mass per direction (free DOFs)
  /// "vertical", "lateral", "longitudinal" or "torsional": the DOF type (uz+ry, uy+rz,
  /// ux, rx) holding the largest share of the mode's kinetic energy.
  std::vector<std::string> dominant_direction;
  /// Per mode, max |phi| over every translational full DOF (m per unit modal amplitude):
  /// bounds how far the mode moves the structure, whichever rows are kept.
  Eigen::VectorXd max_translation;
};

/// Component `mode` of the shape at a point of full-DOF weights, from `shapes_full` or
/// from `rows` (which must then hold the weights' DOFs; throws vbi::Error otherwise).
double mode_at(const ModalResult& modes, const fem::DofWeights& weights, int mode);

class ModeCache;

/// With a cache, the eigenpairs of an identical earlier solve (same K, M and request)
/// are read instead of computed, and a fresh solve is stored.
ModalResult modal_analysis(const Model& model, const AssembledModel& system,
                           const ModalRequest& request, const ModeCache* cache = nullptr);

/// A case's modal selection (analysis.modes / analysis.max_frequency_hz), written once
/// for the runs and for `vbi modal`.
struct ModalSelection {
  int modes = 0;                  ///< > 0: retain this many modes ...
  double max_frequency_hz = 0.0;  ///< ... else every mode up to this frequency (Hz, > 0)
};

/// The modes a case reports: the selection's modes, and at least ten (results contract:
/// ten frequencies are always reported) or every mode of a smaller model.
ModalResult selected_modes(const Model& model, const AssembledModel& system,
                           const ModalSelection& selection, const ModeCache* cache = nullptr,
                           const ShapeSelection& shapes = {});

/// How many eigenpairs selected_modes would solve for: 0 when `cache` holds them, else the
/// Sturm count below the selection's frequency limit (capped by the count), or the count.
/// One factorization of K - lambda M, a few per cent of a solve's: for scheduling a study's
/// bridges longest first.
int modes_to_solve(const AssembledModel& system, const ModalSelection& selection,
                   const ModeCache* cache = nullptr);

/// How many of `modes` the selection retains (a prefix). Throws InputError when a
/// frequency limit lies below the first mode.
int retained_mode_count(const ModalResult& modes, const ModalSelection& selection);

/// The first `count` modes, every per-mode field sliced alike.
ModalResult leading_modes(const ModalResult& modes, int count);

}  // namespace vbi::fem
