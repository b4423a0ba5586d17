#include "vbi/coupling/modal_bridge.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "modal_kernels.h"
#include "vbi/core/error.h"
#include "vbi/fem/model.h"

namespace vbi::coupling {

namespace {

class DiagonalOperator : public EffectiveOperator {
 public:
  explicit DiagonalOperator(Vector inverse) : inverse_(std::move(inverse)) {}
  void solve_in_place(Eigen::Ref<Matrix> x) const override { x = inverse_.asDiagonal() * x; }
  const Vector* inverse_diagonal() const override { return &inverse_; }

 private:
  Vector inverse_;
};

}  // namespace

Matrix BridgeRepresentation::full_displacements(const Matrix& qs) const {
  Matrix out;
  for (Eigen::Index k = 0; k < qs.cols(); ++k) {
    Vector u = full_displacement(qs.col(k));
    if (k == 0) out.resize(u.size(), qs.cols());
    out.col(k) = u;
  }
  return out;
}

Vector BridgeRepresentation::project(const fem::DofWeights& weights) const {
  Vector out = Vector::Zero(size());
  add_projection(weights, 1.0, out);
  return out;
}

void BridgeRepresentation::add_cubic_projection(const CubicTerm* terms, int count,
                                                Eigen::Ref<Matrix> out) const {
  fem::DofWeights one(1);
  for (int k = 0; k < count; ++k)
    for (int p = 0; p < 4; ++p) {
      one[0] = {terms[k].dof, terms[k].c[p]};
      add_projection(one, 1.0, out.col(p));
    }
}

ModalBridge::ModalBridge(const fem::ModalResult& modes, Vector damping_ratio)
    : ModalBridge(modes.shapes_full, modes.omega, std::move(damping_ratio)) {}

ModalBridge::ModalBridge(const Eigen::Ref<const Matrix>& shapes_full, const Vector& omega,
                         Vector damping_ratio)
    : omega_(omega), zeta_(std::move(damping_ratio)) {
  shapes_.own(shapes_full.transpose());
  set_up();
  max_translation_ = Vector::Zero(omega_.size());
  const fem::ModeRows::View rows = by_dof();
  for (Eigen::Index dof = 0; dof < rows.cols(); ++dof)
    if (dof % fem::kDofsPerNode < 3)
      max_translation_ = max_translation_.cwiseMax(rows.col(dof).cwiseAbs());
}

ModalBridge::ModalBridge(fem::ModeRows rows, const Vector& omega, Vector damping_ratio,
                         Vector max_translation)
    : shapes_(std::move(rows)),
      omega_(omega),
      zeta_(std::move(damping_ratio)),
      max_translation_(std::move(max_translation)) {
  // Every DOF in order: plain indexing, as from a full matrix.
  const std::vector<int>& of_dof = shapes_.column;
  bool identity = static_cast<Eigen::Index>(of_dof.size()) == shapes_.by_dof().cols();
  for (std::size_t i = 0; identity && i < of_dof.size(); ++i)
    identity = of_dof[i] == static_cast<int>(i);
  if (identity) shapes_.column.clear();
  set_up();
  if (max_translation_.size() != omega_.size())
    throw Error(
        fmt::format("{} translation bounds for {} modes", max_translation_.size(), omega_.size()));
}

void ModalBridge::set_up() {
  if (shapes_.modes() != omega_.size())
    throw Error(fmt::format("{} mode shapes for {} frequencies", shapes_.modes(), omega_.size()));
  if (zeta_.size() != omega_.size())
    throw Error(fmt::format("{} damping ratios for {} modes", zeta_.size(), omega_.size()));
  for (Eigen::Index i = 0; i < zeta_.size(); ++i)
    if (!(zeta_[i] >= 0.0 && zeta_[i] < 1.0))
      throw InputError(
          fmt::format("modal damping ratio {} of mode {} outside [0, 1)", zeta_[i], i + 1));
  c_ = (2.0 * zeta_.array() * omega_.array()).matrix();
  k_ = omega_.array().square().matrix();
}

Vector ModalBridge::coordinate_limits(double physical) const {
  // |q_m| max|phi_m| bounds the mode's largest translation: a mode of large modal mass
  // (small phi) may reach a large amplitude before the deck moves far.
  Vector out(omega_.size());
  for (Eigen::Index m = 0; m < out.size(); ++m)
    out[m] = max_translation_[m] > 0 ? physical / max_translation_[m]
                                     : std::numeric_limits<double>::infinity();
  return out;
}

void ModalBridge::internal_force(const Eigen::Ref<const Vector>& d,
                                 const Eigen::Ref<const Vector>& v, Vector& out) const {
  out = (c_.array() * v.array() + k_.array() * d.array()).matrix();
}

std::shared_ptr<const EffectiveOperator> ModalBridge::effective(double beta_dt2,
                                                                double gamma_dt) const {
  std::lock_guard lock(mutex_);
  if (effective_ && effective_->beta_dt2 == beta_dt2 && effective_->gamma_dt == gamma_dt)
    return effective_;
  // A = I + gamma dt C + beta dt^2 K is diagonal: store its inverse.
  Vector diagonal = (1.0 + gamma_dt * c_.array() + beta_dt2 * k_.array()).matrix();
  auto op = std::make_shared<DiagonalOperator>(diagonal.cwiseInverse());
  op->beta_dt2 = beta_dt2;
  op->gamma_dt = gamma_dt;
  effective_ = op;
  return op;
}

void ModalBridge::add_projection(const fem::DofWeights& weights, double scale,
                                 Eigen::Ref<Vector> out) const {
  const fem::ModeRows::View rows = by_dof();
  for (const auto& [dof, w] : weights) out += (scale * w) * rows.col(column(dof));
}

Eigen::Index ModalBridge::column(int dof) const {
  const std::vector<int>& of_dof = shapes_.column;
  if (of_dof.empty()) return dof;
  const int c = dof >= 0 && dof < static_cast<int>(of_dof.size())
                    ? of_dof[static_cast<std::size_t>(dof)]
                    : -1;
  if (c < 0)
    throw Error(fmt::format(
        "the modal bridge keeps no mode shape row for {}",
        fmt::format("DOF {} of node {}", dof % fem::kDofsPerNode, dof / fem::kDofsPerNode)));
  return c;
}

void ModalBridge::add_cubic_projection(const CubicTerm* terms, int count,
                                       Eigen::Ref<Matrix> out) const {
  // The rows of the DOFs are contiguous over the modes (by_dof() columns): one pass over
  // each, four accumulators per mode (modal_kernels.h), in chunks of a fixed size on the stack.
  constexpr int kChunk = 32;
  const fem::ModeRows::View shapes = by_dof();
  const double* rows[kChunk];
  double c[4 * kChunk];
  for (int k0 = 0; k0 < count; k0 += kChunk) {
    const int k1 = std::min(count, k0 + kChunk);
    for (int k = k0; k < k1; ++k) {
      rows[k - k0] = shapes.col(column(terms[k].dof)).data();
      for (int p = 0; p < 4; ++p) c[4 * (k - k0) + p] = terms[k].c[p];
    }
    kernels::add_cubic_rows(size(), k1 - k0, rows, c, out.data(), out.outerStride());
  }
}

void ModalBridge::require_every_row() const {
  if (!shapes_.column.empty())
    throw Error(
        "the modal bridge keeps only the mode shape rows of the deck; full displacements (frames, "
        "VTK) need the analysis to keep every DOF");
}

Vector ModalBridge::full_displacement(const Vector& q) const {
  require_every_row();
  return by_dof().transpose() * q;
}

Matrix ModalBridge::full_displacements(const Matrix& qs) const {
  require_every_row();
  // In blocks of DOF rows: the whole DOFs x modes product at once makes Eigen pack the
  // transposed shapes into a fresh buffer of about 110 MB per call on the arch (27,600
  // page faults; 128 ms against 77 ms for 32 states, measured). Each output entry sums
  // over the modes in the same order either way, so the bits are the same.
  constexpr Eigen::Index kRows = 512;
  const fem::ModeRows::View shapes = by_dof();
  const Eigen::Index n = shapes.cols();
  Matrix out(n, qs.cols());
  for (Eigen::Index r0 = 0; r0 < n; r0 += kRows) {
    const Eigen::Index rows = std::min(kRows, n - r0);
    out.middleRows(r0, rows).noalias() = shapes.middleCols(r0, rows).transpose() * qs;
  }
  return out;
}

std::string ModalBridge::dof_name(int i) const {
  return fmt::format("bridge mode {} ({:.3f} Hz)", i + 1, omega_[i] / (2.0 * std::numbers::pi));
}

double ModalBridge::highest_frequency_hz() const {
  return omega_.size() > 0 ? omega_.maxCoeff() / (2.0 * std::numbers::pi) : 0.0;
}

Vector rayleigh_modal_damping(const Vector& omega, double a0, double a1) {
  Vector z(omega.size());
  for (Eigen::Index i = 0; i < omega.size(); ++i) {
    // Rigid-body modes (omega ~ 0) would get infinite mass-proportional damping.
    z[i] = omega[i] > 1e-9 ? a0 / (2.0 * omega[i]) + a1 * omega[i] / 2.0 : 0.0;
  }
  return z;
}

}  // namespace vbi::coupling
