#include "vbi/coupling/vbi_system.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "modal_kernels.h"
#include "vbi/core/error.h"
#include "vbi/coupling/modal_bridge.h"

namespace vbi::coupling {

namespace {

std::vector<int> relative_offsets(const std::vector<VehicleInstance>& vehicles) {
  std::vector<int> o;
  int n = 0;
  for (const auto& v : vehicles) {
    o.push_back(n);
    n += v.assembled.size();
  }
  return o;
}

int total_dofs(const std::vector<VehicleInstance>& vehicles) {
  int n = 0;
  for (const auto& v : vehicles) n += v.assembled.size();
  return n;
}

}  // namespace

VbiSystem::VbiSystem(const fem::Model& model, const fem::Deck& deck,
                     const BridgeRepresentation& bridge, std::vector<VehicleInstance> vehicles,
                     std::shared_ptr<const road::Profile> road)
    : bridge_(bridge),
      modal_(dynamic_cast<const ModalBridge*>(&bridge)),
      vehicles_(std::move(vehicles)),
      road_(road),
      bridge_size_(bridge.size()),
      vehicle_dofs_(total_dofs(vehicles_)),
      channels_(model, deck, bridge, vehicles_, std::move(road), vehicle_dofs_,
                relative_offsets(vehicles_)) {
  const int nv = vehicle_dofs_;
  Mv_ = Matrix::Zero(nv, nv);
  Cv_ = Matrix::Zero(nv, nv);
  Kv_ = Matrix::Zero(nv, nv);
  Qv_ = Matrix::Zero(nv, static_cast<Eigen::Index>(vehicles_.size()));
  accelerations_ = Vector::Zero(static_cast<Eigen::Index>(vehicles_.size()));
  const std::vector<int> rel = relative_offsets(vehicles_);
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    const auto& v = vehicles_[k];
    const auto& av = v.assembled;
    const int o = rel[k], n = av.size();
    vehicle_offset_.push_back(bridge_size_ + o);
    if (n == 0) continue;
    Mv_.block(o, o, n, n) = av.M;
    Cv_.block(o, o, n, n) = av.C;
    Kv_.block(o, o, n, n) = av.K;
    Qv_.block(o, static_cast<Eigen::Index>(k), n, 1) = av.inertia_load;
    // The assembled K and C hold the tyres on a rigid road; here the tyres are the
    // contact channels instead, so their share comes out of the vehicle block.
    for (std::size_t t = 0; t < v.model.tyres.size(); ++t) {
      const auto& tyre = v.model.tyres[t];
      Kv_.block(o, o, n, n) -=
          tyre.kz * av.bz[t] * av.bz[t].transpose() + tyre.ky * av.by[t] * av.by[t].transpose();
      Cv_.block(o, o, n, n) -=
          tyre.cz * av.bz[t] * av.bz[t].transpose() + tyre.cy * av.by[t] * av.by[t].transpose();
    }
  }
  const int nb = bridge_size_, nc = channels_.count();
  ib_.resize(nb);
  av0_ = Vector::Zero(nv);
  R_.resize(nb, nc + 1);
  X_.resize(nb, 3);
  P_.resize(nc, 3);
  Q_ = Matrix::Zero(4 * nc, 4 * nc);
  wf_ = Vector::Zero(nc);
  Uwf_.resize(nb);
  G_.resize(nc, nc);
  for (Vector* w : {&Ud_, &Uv_, &Uslope_d_, &Bd_, &Bv_, &Uab0_, &Bav0_, &delta_, &rate_, &f0_, &s_,
                    &W_, &F_, &rhs_})
    w->setZero(nc);
  last_force_ = Vector::Zero(nc);
  for (int i = 0; i < nc; ++i) W_[i] = channels_.channel(i).preload;
  act_.assign(static_cast<std::size_t>(nc), 0);
  active_list_.reserve(static_cast<std::size_t>(nc));
  factor_.size_for(nc);
}

std::string VbiSystem::dof_name(int i) const {
  if (i < bridge_size_) return bridge_.dof_name(i);
  for (std::size_t k = vehicles_.size(); k-- > 0;) {
    if (i >= vehicle_offset_[k])
      return fmt::format("{}.{}", vehicles_[k].name,
                         vehicles_[k].assembled.dof_names[i - vehicle_offset_[k]]);
  }
  return fmt::format("DOF {}", i);
}

Vector VbiSystem::displacement_limits() const {
  Vector limits(size());
  limits.head(bridge_size_) = bridge_.coordinate_limits(kRunawayDisplacement);
  limits.tail(vehicle_dofs_).setConstant(kRunawayDisplacement);
  return limits;
}

void VbiSystem::channel_kinematics(const Vector& d, const Vector& v, bool bridge_projected) {
  const int nb = bridge_size_, nv = vehicle_dofs_;
  const auto U = channels_.U();
  const Matrix& B = channels_.B();
  if (!bridge_projected) {
    Ud_.noalias() = U.transpose() * d.head(nb);
    Uv_.noalias() = U.transpose() * v.head(nb);
  }
  if (convective_ && !bridge_projected)
    Uslope_d_.noalias() = channels_.U_slope().transpose() * d.head(nb);
  if (nv > 0) {
    Bd_.noalias() = B.transpose() * d.tail(nv);
    Bv_.noalias() = B.transpose() * v.tail(nv);
  }
  for (int i = 0; i < channels_.count(); ++i) {
    const auto& ch = channels_.channel(i);
    delta_[i] = Ud_[i] + ch.r - Bd_[i];
    // d/dt of U(x(t)) q: the deck velocity under the tyre plus the deck slope times the
    // contact point's speed (the convective term; issue 12, item 2).
    double deck_rate = Uv_[i];
    if (convective_) deck_rate += ch.x_rate * Uslope_d_[i];
    rate_[i] = deck_rate + ch.r_rate - Bv_[i];
  }
}

Vector VbiSystem::inertia_load(double t) const {
  Vector a(static_cast<Eigen::Index>(vehicles_.size()));
  for (std::size_t k = 0; k < vehicles_.size(); ++k)
    a[static_cast<Eigen::Index>(k)] = vehicles_[k].acceleration_at(t);
  return Qv_ * a;
}

Vector VbiSystem::equilibrium_state(double t) const {
  Vector x = Vector::Zero(vehicle_dofs_);
  if (vehicle_dofs_ == 0) return x;
  // (K_v + sum k B B^T) x = sum k B r + Q_inertia: the vehicle resting on the rough, undeformed
  // road, pitched by its longitudinal inertia if it accelerates at t.
  Matrix K = Kv_;
  Vector f = inertia_load(t);
  for (int i = 0; i < channels_.count(); ++i) {
    const auto& ch = channels_.channel(i);
    if (!ch.vertical) continue;
    const auto& v = vehicles_[ch.vehicle];
    double r = road_ ? road_->height(v.tyre_x(ch.tyre, t), v.tyre_track(ch.tyre)) : 0.0;
    const auto b = channels_.B().col(i);
    K += ch.k * b * b.transpose();
    f += ch.k * r * b;
  }
  return K.ldlt().solve(f);
}

double VbiSystem::highest_vehicle_frequency_hz() const {
  if (vehicle_dofs_ == 0) return 0.0;
  Matrix K = Kv_;
  for (int i = 0; i < channels_.count(); ++i) {
    const auto b = channels_.B().col(i);
    K += channels_.channel(i).k * b * b.transpose();
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> es(K, Mv_, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) return 0.0;
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff())) / (2.0 * std::numbers::pi);
}

void VbiSystem::initial_acceleration(double t0, const Vector& d0, const Vector& v0, Vector& a0) {
  channels_.update(t0, convective_);
  channel_kinematics(d0, v0, false);
  const auto U = channels_.U();
  Vector fb = Vector::Zero(bridge_size_), fv = Vector::Zero(vehicle_dofs_);
  for (int i = 0; i < channels_.count(); ++i) {
    const auto& ch = channels_.channel(i);
    const double F = ch.k * delta_[i] + ch.c * rate_[i];
    last_force_[i] = F;
    fb -= U.col(i) * (ch.preload + F);
    if (vehicle_dofs_ > 0) fv += channels_.B().col(i) * F;
  }
  Vector ib(bridge_size_);
  bridge_.internal_force(d0.head(bridge_size_), v0.head(bridge_size_), ib);
  fb -= ib;
  a0.resize(size());
  a0.head(bridge_size_) =
      fb.squaredNorm() > 0 ? bridge_.solve_mass(fb) : Vector::Zero(bridge_size_);
  if (vehicle_dofs_ > 0) {
    fv += inertia_load(t0) - Cv_ * v0.tail(vehicle_dofs_) - Kv_ * d0.tail(vehicle_dofs_);
    a0.tail(vehicle_dofs_) = Mv_.ldlt().solve(fv);
  }
}

void VbiSystem::prepare_step(double beta_dt2, double gamma_dt) {
  if (factors_.bridge && beta_dt2 == factors_.beta_dt2 && gamma_dt == factors_.gamma_dt) return;
  factors_.bridge = bridge_.effective(beta_dt2, gamma_dt);
  factors_.beta_dt2 = beta_dt2;
  factors_.gamma_dt = gamma_dt;
  q_valid_ = false;  // Q is made with this step size's A^-1
  const int nv = vehicle_dofs_, nc = channels_.count();
  if (nv > 0) {
    Eigen::LDLT<Matrix> Av(Mv_ + gamma_dt * Cv_ + beta_dt2 * Kv_);
    factors_.AvC = Av.solve(Cv_);
    factors_.AvK = Av.solve(Kv_);
    factors_.AvQ = Av.solve(Qv_);
    factors_.Z = Av.solve(channels_.B());
    factors_.H = channels_.B().transpose() * factors_.Z;
  } else {
    factors_.Z = Matrix::Zero(0, nc);
    factors_.H = Matrix::Zero(nc, nc);
  }
}

void VbiSystem::ForceFactor::size_for(int channels) {
  lu.resize(channels, channels);
  pivot.resize(static_cast<std::size_t>(channels));
  active.reserve(static_cast<std::size_t>(channels));
}

void VbiSystem::factor_forces(ForceFactor& f, int na) {
  auto& S = f.lu;
  for (int k = 0; k < na; ++k) {
    int p = k;
    for (int i = k + 1; i < na; ++i)
      if (std::abs(S(i, k)) > std::abs(S(p, k))) p = i;
    f.pivot[static_cast<std::size_t>(k)] = p;
    // Only the columns still to be eliminated move: each multiplier stays where it was used,
    // so that substitute_forces replays the elimination step by step.
    if (p != k) S.row(k).segment(k, na - k).swap(S.row(p).segment(k, na - k));
    const double pivot = S(k, k);
    for (int i = k + 1; i < na; ++i) {
      const double l = S(i, k) / pivot;
      S(i, k) = l;
      if (l == 0.0) continue;
      for (int j = k + 1; j < na; ++j) S(i, j) -= l * S(k, j);
    }
  }
}

void VbiSystem::substitute_forces(const ForceFactor& f, int na) {
  const auto& S = f.lu;
  for (int k = 0; k < na; ++k) {
    const int p = f.pivot[static_cast<std::size_t>(k)];
    if (p != k) std::swap(rhs_[k], rhs_[p]);
    for (int i = k + 1; i < na; ++i) {
      const double l = S(i, k);
      if (l == 0.0) continue;
      rhs_[i] -= l * rhs_[k];
    }
  }
  for (int k = na; k-- > 0;) {
    double r = rhs_[k];
    for (int j = k + 1; j < na; ++j) r -= S(k, j) * rhs_[j];
    rhs_[k] = r / S(k, k);
  }
}

void VbiSystem::modal_influence(const Vector& dinv) {
  const int nc = channels_.count(), nb = bridge_size_;
  const auto C = channels_.coefficients();
  // Q_ij = C_i^T A^-1 C_j changes only when channel i or j enters a new interval (on the
  // arch's deck every ~90 steps, the joints' short intervals included): G_ij = p_i^T Q_ij p_j
  // then costs 16 products instead of a bridge-length dot product. A renewed channel's 4 x 4
  // blocks come one pass over the two channels' eight vectors each (modal_kernels.h), without
  // packing C into a GEMM's panels; a block of two renewed channels is made once.
  auto cols = [&](int i, const double** out) {
    for (int p = 0; p < 4; ++p) out[p] = C.col(4 * i + p).data();
  };
  for (int i = 0; i < nc; ++i) {
    const bool renew_i = !q_valid_ || channels_.moved(i);
    if (!renew_i) continue;
    const double *a[4], *b[4];
    cols(i, a);
    for (int j = 0; j < nc; ++j) {
      if (j < i && (!q_valid_ || channels_.moved(j))) continue;  // made as block (j, i)
      cols(j, b);
      double t[16];
      kernels::weighted_block(nb, a, b, dinv.data(), t);
      for (int p = 0; p < 4; ++p)
        for (int q = 0; q < 4; ++q)
          Q_(4 * i + p, 4 * j + q) = Q_(4 * j + q, 4 * i + p) = t[4 * p + q];
    }
  }
  q_valid_ = true;
  // G_ij = p_i^T Q_ij p_j for j <= i, mirrored. Q is stored exactly symmetric, so Q_ij's row
  // p is read as Q_ji's column p: contiguous.
  const Vector& pw = channels_.powers();
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j <= i; ++j) {
      double g = 0.0;
      for (int p = 0; p < 4; ++p) {
        const double* col = Q_.col(4 * i + p).data() + 4 * j;
        double row = 0.0;
        for (int q = 0; q < 4; ++q) row += col[q] * pw[4 * j + q];
        g += pw[4 * i + p] * row;
      }
      G_(i, j) = G_(j, i) = g;
    }
}

void VbiSystem::contact_forces(double t, double beta_dt2, double gamma_dt, const Vector& dp,
                               const Vector& vp, const Matrix& G, ForceFactor& factor, long epoch) {
  const int nv = vehicle_dofs_, nc = channels_.count();
  const Matrix& B = channels_.B();
  if (nv > 0) {
    av0_.noalias() = -factors_.AvC * vp.tail(nv);
    av0_.noalias() -= factors_.AvK * dp.tail(nv);
    // Longitudinal inertia couples (docs/vehicle-motion.md); zero at constant speed.
    for (std::size_t k = 0; k < vehicles_.size(); ++k)
      accelerations_[static_cast<Eigen::Index>(k)] = vehicles_[k].acceleration_at(t);
    if (accelerations_.squaredNorm() > 0.0) av0_.noalias() += factors_.AvQ * accelerations_;
    Bav0_.noalias() = B.transpose() * av0_;
  }
  const Matrix& H = factors_.H;  // B_i . A_v^-1 B_j
  for (int i = 0; i < nc; ++i) {
    const auto& ch = channels_.channel(i);
    f0_[i] = ch.k * delta_[i] + ch.c * rate_[i];
    s_[i] = beta_dt2 * ch.k + gamma_dt * ch.c;
  }

  bool settled = false;
  for (int iteration = 0; iteration < 30 && !settled; ++iteration) {
    active_list_.clear();
    for (int i = 0; i < nc; ++i) {
      act_[i] = channels_.active(i) ? 1 : 0;
      if (act_[i])
        active_list_.push_back(i);
      else
        F_[i] = -W_[i];  // airborne: the tyre carries nothing (the vehicle loses W)
    }
    const int na = static_cast<int>(active_list_.size());
    if (na > 0) {
      const bool reuse = factor.epoch == epoch && factor.active == active_list_;
      for (int p = 0; p < na; ++p) {
        const int i = active_list_[p];
        double r = f0_[i] + s_[i] * (Uab0_[i] - Bav0_[i]);
        for (int q = 0; q < na; ++q) {
          const int j = active_list_[q];
          if (!reuse) factor.lu(p, q) = (p == q ? 1.0 : 0.0) + s_[i] * (G(i, j) + H(i, j));
          r -= s_[i] * G(i, j) * W_[j];
        }
        for (int j = 0; j < nc; ++j)
          if (!act_[j]) r -= s_[i] * H(i, j) * F_[j];
        rhs_[p] = r;
      }
      if (!reuse) {
        factor_forces(factor, na);
        factor.epoch = epoch;
        factor.active = active_list_;
      }
      substitute_forces(factor, na);
      for (int p = 0; p < na; ++p) F_[active_list_[p]] = rhs_[p];
    }
    for (int j = 0; j < nc; ++j) wf_[j] = act_[j] ? W_[j] + F_[j] : 0.0;

    // Unilateral contact: release tyres that would pull, land those that touch again. The
    // penetration of a tyre in the air needs only channel quantities:
    // U.a_b = U.a_b0 - G wf and B.a_v = B.a_v0 + H F.
    settled = true;
    for (int i = 0; i < nc; ++i) {
      const auto& ch = channels_.channel(i);
      if (!ch.vertical) continue;
      if (channels_.active(i) && W_[i] + F_[i] < 0.0) {
        channels_.set_active(i, false);
        settled = false;
      } else if (!channels_.active(i)) {
        const double Uab = Uab0_[i] - G.row(i).dot(wf_);
        const double Bav = nv > 0 ? Bav0_[i] + H.row(i).dot(F_) : 0.0;
        const double pen = ch.k * (Ud_[i] + beta_dt2 * Uab + ch.r - (Bd_[i] + beta_dt2 * Bav));
        if (W_[i] + pen > 0.0) {
          channels_.set_active(i, true);
          settled = false;
        }
      }
    }
  }
  if (!settled) ++unsettled_steps_;
  last_force_ = F_;
}

void VbiSystem::solve_acceleration(double t, const integration::StepCoefficients& c,
                                   const Vector& dp, const Vector& vp, Vector& a) {
  const double beta_dt2 = c.beta_dt2, gamma_dt = c.gamma_dt;
  prepare_step(beta_dt2, gamma_dt);
  const int nb = bridge_size_, nc = channels_.count();
  const Vector* dinv = factors_.bridge->inverse_diagonal();
  const ModalBridge* modal = modal_;

  // The load-free bridge acceleration a_b0 = A_b^-1 (-(C v + K d)) and the channels'
  // influence G = U^T A_b^-1 U.
  if (dinv && modal) {
    // Modal form: A_b and C, K are diagonal, so no solve; a_b0 in one pass, then U^T d,
    // U^T v, U^T a_b0 in the same sweep that evaluates each channel's row U_i.
    kernels::load_free_acceleration(nb, dinv->data(), modal->damping_diagonal().data(),
                                    modal->stiffness_diagonal().data(), dp.data(), vp.data(),
                                    X_.col(2).data());
    TyreChannels::RowProducts rp;
    rp.d = dp.data();
    rp.v = vp.data();
    rp.a = X_.col(2).data();
    rp.ud = Ud_.data();
    rp.uv = Uv_.data();
    rp.ua = Uab0_.data();
    rp.us = Uslope_d_.data();
    channels_.update(t, convective_, &rp);
  } else {
    channels_.update(t, convective_);
    bridge_.internal_force(dp.head(nb), vp.head(nb), ib_);
  }
  const auto U = channels_.U();
  if (dinv) {
    if (!modal) {
      // A diagonal operator of another bridge form: one product gives U^T [d | v | a_b0].
      X_.col(0) = dp.head(nb);
      X_.col(1) = vp.head(nb);
      X_.col(2) = -(dinv->array() * ib_.array()).matrix();
      P_.noalias() = U.transpose() * X_;
      Ud_ = P_.col(0);
      Uv_ = P_.col(1);
      Uab0_ = P_.col(2);
      if (convective_) Uslope_d_.noalias() = channels_.U_slope().transpose() * dp.head(nb);
    }
    modal_influence(*dinv);
  } else {
    // One multi-right-hand-side solve: [a_b0 | Y] = A_b^-1 [-(C v + K d) | U].
    R_.col(0) = -ib_;
    R_.rightCols(nc) = U;
    factors_.bridge->solve_in_place(R_);
    G_.noalias() = U.transpose() * R_.rightCols(nc);  // U_i . A_b^-1 U_j
    Uab0_.noalias() = U.transpose() * R_.col(0);
  }
  channel_kinematics(dp, vp, dinv != nullptr);
  contact_forces(t, beta_dt2, gamma_dt, dp, vp, G_, factor_, ++epoch_);

  // a_b = a_b0 - A_b^-1 U wf, a_v = a_v0 + A_v^-1 B F.
  if (dinv) {
    kernels::subtract_channel_loads(nb, nc, U.data(), U.outerStride(), wf_.data(), dinv->data(),
                                    X_.col(2).data(), a.data());
  } else {
    a.head(nb) = R_.col(0);
    a.head(nb).noalias() -= R_.rightCols(nc) * wf_;
  }
  vehicle_acceleration(a);
}

void VbiSystem::vehicle_acceleration(Vector& a) const {
  const int nv = vehicle_dofs_;
  if (nv > 0) {
    a.tail(nv) = av0_;
    a.tail(nv).noalias() += factors_.Z * F_;
  }
}

void VbiSystem::accept_step(double t, const Vector&, const Vector&, const Vector&) {
  channels_.accept(t, last_force_);
}

}  // namespace vbi::coupling
