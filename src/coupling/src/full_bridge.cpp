#include "vbi/coupling/full_bridge.h"

#include <fmt/format.h>

#include "vbi/core/error.h"
#include "vbi/fem/model.h"

namespace vbi::coupling {

namespace {

// CHOLMOD keeps solve workspace inside the factor, so concurrent solves on one
// factor are serialised; the full form is the reference, not the fast path.
class CholmodOperator : public EffectiveOperator {
 public:
  explicit CholmodOperator(const fem::SparseMatrix& A) { factor_.factor(A); }
  void solve_in_place(Eigen::Ref<Matrix> x) const override {
    if (x.cols() == 0) return;
    std::lock_guard lock(mutex_);
    work_ = x;  // one multi-right-hand-side solve for all columns
    x = factor_.solve(work_);
  }

 private:
  linsolve::CholmodFactor factor_;
  mutable std::mutex mutex_;
  mutable Matrix work_;
};

}  // namespace

FullBridge::FullBridge(const fem::AssembledModel& system, double a0, double a1,
                       double highest_frequency_hz)
    : K_(system.K), M_(system.M), T_(system.T), T_rows_(system.T), f_high_(highest_frequency_hz) {
  C_ = a0 * M_ + a1 * K_;
}

void FullBridge::internal_force(const Eigen::Ref<const Vector>& d,
                                const Eigen::Ref<const Vector>& v, Vector& out) const {
  out = C_ * v + K_ * d;
}

std::shared_ptr<const EffectiveOperator> FullBridge::effective(double beta_dt2,
                                                               double gamma_dt) const {
  std::lock_guard lock(mutex_);
  if (effective_ && effective_->beta_dt2 == beta_dt2 && effective_->gamma_dt == gamma_dt)
    return effective_;
  fem::SparseMatrix A = M_ + gamma_dt * C_ + beta_dt2 * K_;
  auto op = std::make_shared<CholmodOperator>(A);
  op->beta_dt2 = beta_dt2;
  op->gamma_dt = gamma_dt;
  effective_ = op;
  return op;
}

Vector FullBridge::solve_mass(const Vector& rhs) const {
  std::lock_guard lock(mutex_);
  if (!mass_.factored()) {
    try {
      mass_.factor(M_);
    } catch (const SolverError& e) {
      throw SolverError(
          std::string("the bridge mass matrix is singular (lumped mass without rotary "
                      "inertia?), so a vehicle cannot start on the deck: ") +
          e.what());
    }
  }
  return mass_.solve(rhs);
}

void FullBridge::add_projection(const fem::DofWeights& weights, double scale,
                                Eigen::Ref<Vector> out) const {
  // w^T u_full = w^T T q: accumulate the rows of T named by the weights.
  for (const auto& [dof, w] : weights)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(T_rows_, dof); it; ++it)
      out[it.col()] += scale * w * it.value();
}

Vector FullBridge::coordinate_limits(double physical) const {
  return Vector::Constant(size(), physical);  // the reduced DOFs are nodal translations/rotations
}

std::string FullBridge::dof_name(int i) const {
  // Name the full DOF that this reduced coordinate drives most directly.
  static const char* kNames[] = {"ux", "uy", "uz", "rx", "ry", "rz"};
  for (Eigen::SparseMatrix<double>::InnerIterator it(T_, i); it; ++it) {
    int full = static_cast<int>(it.row());
    return fmt::format("bridge node {} {}", full / fem::kDofsPerNode,
                       kNames[full % fem::kDofsPerNode]);
  }
  return fmt::format("bridge DOF {}", i);
}

}  // namespace vbi::coupling
