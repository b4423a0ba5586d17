#pragma once
// Full FE bridge: q are all reduced DOFs; C = a0 M + a1 K (Rayleigh). The
// effective matrix M + gamma dt C + beta dt^2 K is factored once by CHOLMOD per
// step size and reused every step; moving contact enters only through right-hand
// sides and a small Schur complement in VbiSystem, never through refactoring.
#include <memory>
#include <mutex>

#include "vbi/coupling/bridge_representation.h"
#include "vbi/fem/assembly.h"
#include "vbi/linsolve/cholmod_factor.h"

namespace vbi::coupling {

class FullBridge : public BridgeRepresentation {
 public:
  FullBridge(const fem::AssembledModel& system, double rayleigh_a0, double rayleigh_a1,
             double highest_frequency_hz);
  int size() const override { return static_cast<int>(K_.rows()); }
  void internal_force(const Eigen::Ref<const Vector>& d, const Eigen::Ref<const Vector>& v,
                      Vector& out) const override;
  std::shared_ptr<const EffectiveOperator> effective(double beta_dt2,
                                                     double gamma_dt) const override;
  Vector solve_mass(const Vector& rhs) const override;
  void add_projection(const fem::DofWeights& weights, double scale,
                      Eigen::Ref<Vector> out) const override;
  Vector full_displacement(const Vector& q) const override { return T_ * q; }
  std::string dof_name(int i) const override;
  Vector coordinate_limits(double physical) const override;
  double highest_frequency_hz() const override { return f_high_; }

 private:
  fem::SparseMatrix K_, M_, C_, T_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> T_rows_;
  double f_high_;
  // The one cache of the effective factor (per step size), and the mass factor made on
  // first use: most runs start with the bridge unloaded and never need it.
  mutable std::mutex mutex_;
  mutable std::shared_ptr<const EffectiveOperator> effective_;
  mutable linsolve::CholmodFactor mass_;
};

}  // namespace vbi::coupling
