#pragma once
// Modal bridge: q are amplitudes of mass-normalised modes, so M = I,
// K = diag(omega^2), C = diag(2 zeta omega), and the effective matrix is diagonal.
#include <mutex>
#include <vector>

#include "vbi/coupling/bridge_representation.h"
#include "vbi/fem/modal.h"

namespace vbi::coupling {

class ModalBridge : public BridgeRepresentation {
 public:
  /// `damping_ratio` per mode (size = modes), each in [0, 1).
  ModalBridge(const fem::ModalResult& modes, Vector damping_ratio);
  /// From the first modes' full-DOF shapes (full DOFs x modes) and circular frequencies
  /// (rad/s), e.g. leading columns of a ModalResult, without copying the whole result.
  ModalBridge(const Eigen::Ref<const Matrix>& shapes_full, const Vector& omega,
              Vector damping_ratio);
  /// From the rows of the DOFs a run reads (as many modes as `omega`), taken over without a
  /// copy, and each mode's largest translation over the whole structure (which the kept
  /// rows alone may not reach). Projections onto other DOFs throw vbi::Error, and
  /// full_displacement needs every DOF's row.
  ModalBridge(fem::ModeRows rows, const Vector& omega, Vector damping_ratio,
              Vector max_translation);
  int size() const override { return static_cast<int>(omega_.size()); }
  void internal_force(const Eigen::Ref<const Vector>& d, const Eigen::Ref<const Vector>& v,
                      Vector& out) const override;
  std::shared_ptr<const EffectiveOperator> effective(double beta_dt2,
                                                     double gamma_dt) const override;
  Vector solve_mass(const Vector& rhs) const override { return rhs; }
  void add_projection(const fem::DofWeights& weights, double scale,
                      Eigen::Ref<Vector> out) const override;
  void add_cubic_projection(const CubicTerm* terms, int count,
                            Eigen::Ref<Matrix> out) const override;
  Vector full_displacement(const Vector& q) const override;
  Matrix full_displacements(const Matrix& qs) const override;
  std::string dof_name(int i) const override;
  Vector coordinate_limits(double physical) const override;
  double highest_frequency_hz() const override;
  /// 2 zeta omega and omega^2 per mode (1/s, 1/s^2): C and K of the modal form.
  const Vector& damping_diagonal() const { return c_; }
  const Vector& stiffness_diagonal() const { return k_; }

 private:
  // Mode shapes stored DOF-major (modes x kept DOFs, column-major), so the row of
  // one DOF over all modes is contiguous: the contact projection reads it at unit stride.
  // Owned, or a view of a mode-cache entry mapped in place. shapes_.column is empty when
  // every DOF is kept in order.
  fem::ModeRows shapes_;
  fem::ModeRows::View by_dof() const { return shapes_.by_dof(); }
  /// Checks the sizes and damping ratios, and forms C and K.
  void set_up();
  Eigen::Index column(int dof) const;  ///< of by_dof(); throws when not kept
  void require_every_row() const;      ///< throws when only some rows are kept
  Vector omega_, zeta_, c_, k_;
  Vector max_translation_;  ///< per mode, max |phi| over the translational DOFs
  mutable std::mutex mutex_;
  mutable std::shared_ptr<const EffectiveOperator> effective_;
};

/// Modal damping ratios from Rayleigh coefficients: zeta = a0 / (2 omega) + a1 omega / 2.
Vector rayleigh_modal_damping(const Vector& omega, double a0, double a1);

}  // namespace vbi::coupling
