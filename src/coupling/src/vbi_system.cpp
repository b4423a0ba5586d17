#include "vbi/coupling/vbi_system.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "vbi/core/error.h"

namespace vbi::coupling {

double VehicleInstance::tyre_x(std::size_t tyre, double t) const {
  return reference_x(t) + direction * model.tyres[tyre].position.x();
}

double VehicleInstance::reference_x(double t) const {
  return start_x + direction * (motion.empty() ? speed * t : motion.distance(t));
}

double VehicleInstance::speed_at(double t) const {
  return motion.empty() ? speed : motion.speed(t);
}

double VehicleInstance::acceleration_at(double t) const {
  return motion.empty() ? 0.0 : motion.acceleration(t);
}

double VehicleInstance::time_to_travel(double s) const {
  return motion.empty() ? s / speed : motion.time_at(s);
}

double VehicleInstance::tyre_y(std::size_t tyre) const {
  return lane_y + direction * model.tyres[tyre].position.y();
}

int VehicleInstance::tyre_track(std::size_t tyre) const {
  return model.tyres[tyre].position.y() >= 0.0 ? 0 : 1;
}

VbiSystem::VbiSystem(const fem::Model& model, const fem::Deck& deck, BridgeRepresentation& bridge,
                     std::vector<VehicleInstance> vehicles,
                     std::shared_ptr<const road::Profile> road)
    : model_(model),
      deck_(deck),
      bridge_(bridge),
      vehicles_(std::move(vehicles)),
      road_(std::move(road)) {
  bridge_size_ = bridge_.size();
  for (const auto& v : vehicles_) {
    vehicle_offset_.push_back(bridge_size_ + vehicle_dofs_);
    vehicle_dofs_ += v.assembled.size();
  }
  const int nv = vehicle_dofs_;
  Mv_ = Matrix::Zero(nv, nv);
  Cv_ = Matrix::Zero(nv, nv);
  Kv_ = Matrix::Zero(nv, nv);
  int tyre_base = 0;
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    const auto& v = vehicles_[k];
    const auto& av = v.assembled;
    const int o = vehicle_offset_[k] - bridge_size_, n = av.size();
    if (n > 0) {
      Mv_.block(o, o, n, n) = av.M;
      Cv_.block(o, o, n, n) = av.C;
      Kv_.block(o, o, n, n) = av.K;
    }
    tyre_index_.push_back(tyre_base);
    std::vector<TyreState> states;
    for (std::size_t t = 0; t < v.model.tyres.size(); ++t) {
      const auto& tyre = v.model.tyres[t];
      auto make = [&](bool vertical) {
        Channel ch;
        ch.vehicle = static_cast<int>(k);
        ch.tyre = static_cast<int>(t);
        ch.vertical = vertical;
        ch.k = vertical ? tyre.kz : tyre.ky;
        ch.c = vertical ? tyre.cz : tyre.cy;
        ch.preload = vertical ? av.static_load[t] : 0.0;
        ch.B = Vector::Zero(nv);
        if (n > 0) {
          const auto& b = vertical ? av.bz[t] : av.by[t];
          ch.B.segment(o, n) = b;
        }
        ch.U = Vector::Zero(bridge_size_);
        return ch;
      };
      channels_.push_back(make(true));
      // Lateral coupling only where the tyre has lateral stiffness and the body can move sideways.
      if (tyre.ky > 0.0 && n > 0 && av.by[t].squaredNorm() > 0.0) channels_.push_back(make(false));
      active_.push_back(1);
      open_loss_.push_back(-1);
      states.push_back({av.static_load[t], true});
    }
    tyre_base += static_cast<int>(v.model.tyres.size());
    // The assembled K and C hold the tyres on a rigid road; here the tyres are the
    // contact channels instead, so their share comes out of the vehicle block.
    if (n > 0) {
      for (std::size_t t = 0; t < v.model.tyres.size(); ++t) {
        const auto& tyre = v.model.tyres[t];
        Kv_.block(o, o, n, n) -=
            tyre.kz * av.bz[t] * av.bz[t].transpose() + tyre.ky * av.by[t] * av.by[t].transpose();
        Cv_.block(o, o, n, n) -=
            tyre.cz * av.bz[t] * av.bz[t].transpose() + tyre.cy * av.by[t] * av.by[t].transpose();
      }
    }
    tyre_states_.push_back(std::move(states));
  }
  last_force_.assign(channels_.size(), 0.0);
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

void VbiSystem::update_channels(double t) {
  for (auto& ch : channels_) {
    const auto& v = vehicles_[ch.vehicle];
    double x = v.tyre_x(ch.tyre, t), y = v.tyre_y(ch.tyre);
    fem::DeckPointWeights w = fem::deck_point_weights(model_, deck_, x, y);
    ch.on_deck = w.on_deck;
    if (w.on_deck) {
      ch.U = bridge_.project(ch.vertical ? w.vertical : w.lateral);
      // Lateral channels act along the vehicle's own y, which is -Y when travelling along -X.
      if (!ch.vertical) ch.U *= static_cast<double>(v.direction);
    } else {
      ch.U.setZero();
    }
    if (ch.vertical && road_) {
      int track = v.tyre_track(ch.tyre);
      ch.r = road_->height(x, track);
      ch.r_rate = road_->slope(x, track) * v.direction * v.speed_at(t);
    } else {
      ch.r = ch.r_rate = 0.0;
    }
  }
}

double VbiSystem::channel_delta(const Channel& ch, const Vector& d, const Vector& v,
                                double* rate) const {
  const auto db = d.head(bridge_size_), vb = v.head(bridge_size_);
  const auto dv = d.tail(vehicle_dofs_), vv = v.tail(vehicle_dofs_);
  double delta = ch.U.dot(db) + ch.r - ch.B.dot(dv);
  if (rate) *rate = ch.U.dot(vb) + ch.r_rate - ch.B.dot(vv);
  return delta;
}

Vector VbiSystem::inertia_load(double t) const {
  Vector q = Vector::Zero(vehicle_dofs_);
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    const auto& v = vehicles_[k];
    const double a = v.acceleration_at(t);
    if (a != 0.0 && v.assembled.size() > 0)
      q.segment(vehicle_offset_[k] - bridge_size_, v.assembled.size()) =
          a * v.assembled.inertia_load;
  }
  return q;
}

Vector VbiSystem::equilibrium_state(double t) const {
  Vector x = Vector::Zero(vehicle_dofs_);
  if (vehicle_dofs_ == 0) return x;
  // (K_v + sum k B B^T) x = sum k B r + Q_inertia: the vehicle resting on the rough, undeformed
  // road, pitched by its longitudinal inertia if it accelerates at t.
  Matrix K = Kv_;
  Vector f = inertia_load(t);
  for (const auto& ch : channels_) {
    if (!ch.vertical) continue;
    const auto& v = vehicles_[ch.vehicle];
    double r = road_ ? road_->height(v.tyre_x(ch.tyre, t), v.tyre_track(ch.tyre)) : 0.0;
    K += ch.k * ch.B * ch.B.transpose();
    f += ch.k * r * ch.B;
  }
  return K.ldlt().solve(f);
}

double VbiSystem::highest_vehicle_frequency_hz() const {
  if (vehicle_dofs_ == 0) return 0.0;
  Matrix K = Kv_;
  for (const auto& ch : channels_) K += ch.k * ch.B * ch.B.transpose();
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> es(K, Mv_, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) return 0.0;
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff())) / (2.0 * M_PI);
}

void VbiSystem::initial_acceleration(double t0, const Vector& d0, const Vector& v0, Vector& a0) {
  update_channels(t0);
  Vector fb = Vector::Zero(bridge_size_), fv = Vector::Zero(vehicle_dofs_);
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const auto& ch = channels_[i];
    double rate = 0;
    double delta = channel_delta(ch, d0, v0, &rate);
    double F = ch.k * delta + ch.c * rate;
    last_force_[i] = F;
    fb -= ch.U * (ch.preload + F);
    fv += ch.B * F;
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

void VbiSystem::solve_acceleration(double t, const integration::StepCoefficients& c,
                                   const Vector& dp, const Vector& vp, Vector& a) {
  const double e = c.beta_dt2, g = c.gamma_dt;
  if (e != prepared_beta_dt2_ || g != prepared_gamma_dt_) {
    bridge_.prepare(e, g);
    if (vehicle_dofs_ > 0) Av_factor_.compute(Mv_ + g * Cv_ + e * Kv_);
    prepared_beta_dt2_ = e;
    prepared_gamma_dt_ = g;
  }
  update_channels(t);
  const int nb = bridge_size_, nv = vehicle_dofs_, nc = static_cast<int>(channels_.size());

  // Load-free accelerations.
  Vector ib(nb);
  bridge_.internal_force(dp.head(nb), vp.head(nb), ib);
  Vector ab0 = bridge_.solve(-ib);
  Vector av0 = Vector::Zero(nv);
  if (nv > 0) av0 = Av_factor_.solve(inertia_load(t) - Cv_ * vp.tail(nv) - Kv_ * dp.tail(nv));

  // Influence of unit channel forces: Y = A_b^-1 U (bridge), Z = A_v^-1 B (vehicles).
  std::vector<int> deck_channels;
  for (int i = 0; i < nc; ++i)
    if (channels_[i].on_deck) deck_channels.push_back(i);
  Matrix Ucols(nb, static_cast<Eigen::Index>(deck_channels.size()));
  for (std::size_t j = 0; j < deck_channels.size(); ++j)
    Ucols.col(static_cast<Eigen::Index>(j)) = channels_[deck_channels[j]].U;
  Matrix Yd = deck_channels.empty() ? Matrix(nb, 0) : bridge_.solve(Ucols);
  Matrix Y = Matrix::Zero(nb, nc);
  for (std::size_t j = 0; j < deck_channels.size(); ++j)
    Y.col(deck_channels[j]) = Yd.col(static_cast<Eigen::Index>(j));
  Matrix Bm(nv, nc), Umat(nb, nc);
  for (int i = 0; i < nc; ++i) {
    Bm.col(i) = channels_[i].B;
    Umat.col(i) = channels_[i].U;
  }
  Matrix Z = nv > 0 ? Matrix(Av_factor_.solve(Bm)) : Matrix::Zero(0, nc);
  Matrix G = Umat.transpose() * Y;  // U_i . A_b^-1 U_j
  Matrix H = Bm.transpose() * Z;    // B_i . A_v^-1 B_j

  Vector f0(nc), s(nc), W(nc), Uab0(nc), Bav0(nc);
  for (int i = 0; i < nc; ++i) {
    const auto& ch = channels_[i];
    double rate = 0;
    double delta = channel_delta(ch, dp, vp, &rate);
    f0[i] = ch.k * delta + ch.c * rate;
    s[i] = e * ch.k + g * ch.c;
    W[i] = ch.preload;
    Uab0[i] = ch.U.dot(ab0);
    Bav0[i] = ch.B.dot(av0);
  }

  Vector F(nc), ab(nb), av(nv);
  std::vector<char> act(nc);
  bool settled = false;
  for (int iteration = 0; iteration < 30 && !settled; ++iteration) {
    std::vector<int> A;
    for (int i = 0; i < nc; ++i) {
      act[i] = active_[tyre_index_[channels_[i].vehicle] + channels_[i].tyre];
      if (act[i])
        A.push_back(i);
      else
        F[i] = -W[i];  // airborne: the tyre carries nothing (the vehicle loses W)
    }
    const int na = static_cast<int>(A.size());
    if (na > 0) {
      Matrix S = Matrix::Identity(na, na);
      Vector rhs(na);
      for (int p = 0; p < na; ++p) {
        int i = A[p];
        double r = f0[i] + s[i] * (Uab0[i] - Bav0[i]);
        for (int q = 0; q < na; ++q) {
          int j = A[q];
          S(p, q) += s[i] * (G(i, j) + H(i, j));
          r -= s[i] * G(i, j) * W[j];
        }
        for (int j = 0; j < nc; ++j)
          if (!act[j]) r -= s[i] * H(i, j) * F[j];
        rhs[p] = r;
      }
      Vector Fa = S.partialPivLu().solve(rhs);
      for (int p = 0; p < na; ++p) F[A[p]] = Fa[p];
    }
    ab = ab0;
    for (int j = 0; j < nc; ++j)
      if (act[j]) ab -= Y.col(j) * (W[j] + F[j]);
    if (nv > 0) av = av0 + Z * F;

    // Unilateral contact: release tyres that would pull, land those that touch again.
    settled = true;
    for (int i = 0; i < nc; ++i) {
      const auto& ch = channels_[i];
      if (!ch.vertical) continue;
      char& state = active_[tyre_index_[ch.vehicle] + ch.tyre];
      if (state && W[i] + F[i] < 0.0) {
        state = 0;
        settled = false;
      } else if (!state) {
        double pen =
            ch.k * (ch.U.dot(dp.head(nb) + e * ab) + ch.r - ch.B.dot(dp.tail(nv) + e * av));
        if (W[i] + pen > 0.0) {
          state = 1;
          settled = false;
        }
      }
    }
  }
  if (!settled) ++unsettled_steps_;
  for (int i = 0; i < nc; ++i) last_force_[i] = F[i];
  a.resize(size());
  a.head(nb) = ab;
  if (nv > 0) a.tail(nv) = av;
}

void VbiSystem::accept_step(double t, const Vector&, const Vector&, const Vector&) {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const auto& ch = channels_[i];
    if (!ch.vertical) continue;
    int flat = tyre_index_[ch.vehicle] + ch.tyre;
    bool on = active_[flat] != 0;
    auto& st = tyre_states_[ch.vehicle][ch.tyre];
    st.in_contact = on;
    st.vertical_force = on ? ch.preload + last_force_[i] : 0.0;
    if (!on && open_loss_[flat] < 0) {
      const auto& v = vehicles_[ch.vehicle];
      losses_.push_back({v.name, v.model.tyres[ch.tyre].name, t, -1.0});
      open_loss_[flat] = static_cast<int>(losses_.size()) - 1;
    } else if (on && open_loss_[flat] >= 0) {
      auto& loss = losses_[open_loss_[flat]];
      loss.duration = t - loss.t_start;
      open_loss_[flat] = -1;
    }
  }
}

}  // namespace vbi::coupling
