#include "vbi/coupling/tyre_channels.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "cubic_fit.h"
#include "modal_kernels.h"

namespace vbi::coupling {

namespace {

// Channel i's row for a Horner sweep: its interval's four coefficient columns, its local
// coordinate s, the column of U it fills and where its four dots go (nullptr when the sweep
// keeps them itself, as the lockstep one does).
kernels::HornerRow horner_row(const Matrix& coeff, Matrix& U, int i, double s, double* dots) {
  const auto C = coeff.middleCols(4 * static_cast<Eigen::Index>(i), 4);
  return {{C.col(0).data(), C.col(1).data(), C.col(2).data(), C.col(3).data()},
          s,
          U.col(i).data(),
          dots};
}

// A sweep's four dots of channel i into one run's products; the slope's is per unit of the
// local coordinate, so it is divided by the interval's length.
void store_dots(const double* dots, double interval_length, bool with_slope,
                const TyreChannels::RowProducts& p, int i) {
  p.ud[i] = dots[0];
  p.uv[i] = dots[1];
  p.ua[i] = dots[2];
  if (with_slope && p.us) p.us[i] = dots[3] / interval_length;
}

}  // namespace

double VehicleInstance::speed_at(double t) const {
  return motion.empty() ? speed : motion.speed(t);
}

double VehicleInstance::acceleration_at(double t) const {
  return motion.empty() ? 0.0 : motion.acceleration(t);
}

double VehicleInstance::time_to_travel(double s) const {
  return motion.empty() ? s / speed : motion.time_at(s);
}

double VehicleInstance::reference_x(double t) const {
  return start_x + direction * (motion.empty() ? speed * t : motion.distance(t));
}

double VehicleInstance::tyre_x(std::size_t tyre, double t) const {
  return reference_x(t) + direction * model.tyres[tyre].position.x();
}

double VehicleInstance::tyre_y(std::size_t tyre) const {
  return lane_y + direction * model.tyres[tyre].position.y();
}

int VehicleInstance::tyre_track(std::size_t tyre) const {
  return model.tyres[tyre].position.y() >= 0.0 ? 0 : 1;
}

TyreChannels::TyreChannels(const fem::Model& model, const fem::Deck& deck,
                           const BridgeRepresentation& bridge,
                           const std::vector<VehicleInstance>& vehicles,
                           std::shared_ptr<const road::Profile> road, int vehicle_dofs,
                           const std::vector<int>& vehicle_offset)
    : model_(model), deck_(deck), bridge_(bridge), vehicles_(vehicles), road_(std::move(road)) {
  std::vector<Vector> b_cols;
  int flat = 0;
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    const auto& v = vehicles_[k];
    const auto& av = v.assembled;
    const int o = vehicle_offset[k], n = av.size();
    std::vector<TyreState> states;
    for (std::size_t t = 0; t < v.model.tyres.size(); ++t, ++flat) {
      const auto& tyre = v.model.tyres[t];
      auto add = [&](bool vertical) {
        Channel ch;
        ch.vehicle = static_cast<int>(k);
        ch.tyre = static_cast<int>(t);
        ch.flat_tyre = flat;
        ch.vertical = vertical;
        ch.k = vertical ? tyre.kz : tyre.ky;
        ch.c = vertical ? tyre.cz : tyre.cy;
        ch.preload = vertical ? av.static_load[t] : 0.0;
        channels_.push_back(ch);
        Vector b = Vector::Zero(vehicle_dofs);
        if (n > 0) b.segment(o, n) = vertical ? av.bz[t] : av.by[t];
        b_cols.push_back(std::move(b));
      };
      add(true);
      // Lateral coupling only where the tyre has lateral stiffness and the body can move sideways.
      if (tyre.ky > 0.0 && n > 0 && av.by[t].squaredNorm() > 0.0) add(false);
      active_.push_back(1);
      open_loss_.push_back(-1);
      states.push_back({av.static_load[t], true});
    }
    tyre_states_.push_back(std::move(states));
  }
  const int nc = count(), nb = bridge_.size();
  B_ = Matrix::Zero(vehicle_dofs, nc);
  for (int i = 0; i < nc; ++i) B_.col(i) = b_cols[static_cast<std::size_t>(i)];
  nb_ = nb;
  const Eigen::Index padded = (nb_ + 7) / 8 * 8;
  U_ = Matrix::Zero(padded, nc);
  dU_ = Matrix::Zero(padded, nc);
  interval_.resize(channels_.size());
  coeff_ = Matrix::Zero(padded, 4 * nc);
  powers_ = Vector::Zero(4 * nc);
  moved_.assign(channels_.size(), 1);
  horner_channel_.reserve(channels_.size());
  row_s_.assign(channels_.size(), 0.0);
  row_dots_.assign(4 * channels_.size(), 0.0);
}

void TyreChannels::locate(std::size_t i) {
  Channel& ch = channels_[i];
  Interval& iv = interval_[i];
  const double sign = ch.vertical ? 1.0 : static_cast<double>(vehicles_[ch.vehicle].direction);
  auto weights_at = [&](double x) {
    fem::DeckPointWeights w = fem::deck_point_weights(model_, deck_, x, ch.y);
    return ch.vertical ? w.vertical : w.lateral;
  };
  const fem::DeckInterval d = fem::deck_point_interval(model_, deck_, ch.x, ch.y);
  auto coeff = coeff_.middleCols(4 * static_cast<Eigen::Index>(i), 4);
  coeff.setZero();
  moved_[i] = 1;
  if (d.x_hi > d.x_lo && ch.x >= d.x_lo && ch.x <= d.x_hi) {
    // A tyre of another axle on the same track line (the rear tandem's two axles) may hold
    // this interval's coefficients already: the same weights give the same numbers, so copy
    // them instead of fitting and projecting again (the shape rows come from main memory).
    for (std::size_t j = 0; j < channels_.size(); ++j) {
      const Channel& other = channels_[j];
      if (j == i || other.vertical != ch.vertical || other.y != ch.y ||
          interval_[j].x_lo != d.x_lo || interval_[j].x_hi != d.x_hi)
        continue;
      const double other_sign =
          other.vertical ? 1.0 : static_cast<double>(vehicles_[other.vehicle].direction);
      if (other_sign != sign) continue;
      coeff = coeff_.middleCols(4 * static_cast<Eigen::Index>(j), 4);
      iv.x_lo = d.x_lo;
      iv.x_hi = d.x_hi;
      return;
    }
    const Eigen::Matrix4d& kToMonomial = cubic_fit::to_monomial();
    const auto& kSamples = cubic_fit::kSamples;
    // Each DOF's weight is a cubic in s: fit its four coefficients first, then project
    // each DOF's row once into the four coefficient vectors (add_cubic_projection).
    poly_.clear();
    for (int k = 0; k < 4; ++k)
      for (const auto& [dof, w] : weights_at(d.x_lo + kSamples[k] * (d.x_hi - d.x_lo))) {
        const int this_dof = dof;  // clang 14 cannot capture a structured binding
        auto it = std::find_if(poly_.begin(), poly_.end(),
                               [this_dof](const CubicTerm& e) { return e.dof == this_dof; });
        if (it == poly_.end()) {
          poly_.push_back(CubicTerm{dof, {0, 0, 0, 0}});
          it = poly_.end() - 1;
        }
        for (int p = 0; p < 4; ++p) it->c[p] += (sign * w) * kToMonomial(k, p);
      }
    bridge_.add_cubic_projection(poly_.data(), static_cast<int>(poly_.size()), coeff.topRows(nb_));
    iv.x_lo = d.x_lo;
    iv.x_hi = d.x_hi;
  } else {
    // Beyond the flexible part of the end beams the weights are those of the beam end:
    // U is constant there. Only this point is covered, so the next step locates again.
    bridge_.add_projection(weights_at(ch.x), sign, coeff.col(0).head(nb_));
    iv.x_lo = iv.x_hi = ch.x;
  }
}

void TyreChannels::update(double t, bool with_slope, const RowProducts* products) {
  update(t, with_slope, products, products ? 1 : 0);
}

void TyreChannels::read_road(Channel& ch) const {
  if (ch.vertical && road_) {
    const int track = vehicles_[ch.vehicle].tyre_track(ch.tyre);
    ch.r = road_->height(ch.x, track);
    ch.r_rate = road_->slope(ch.x, track) * ch.x_rate;
  } else {
    ch.r = ch.r_rate = 0.0;
  }
}

void TyreChannels::follow(const TyreChannels& leader) {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    Channel& ch = channels_[i];
    const Channel& lead = leader.channels_[i];
    ch.x = lead.x;
    ch.y = lead.y;
    ch.x_rate = lead.x_rate;
    ch.on_deck = lead.on_deck;
    read_road(ch);
  }
}

void TyreChannels::update(double t, bool with_slope, const RowProducts* products, int members,
                          const double* blocks) {
  if (members <= 0) products = nullptr;
  std::fill(moved_.begin(), moved_.end(), 0);
  horner_channel_.clear();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    Channel& ch = channels_[i];
    const auto& v = vehicles_[ch.vehicle];
    ch.x = v.tyre_x(ch.tyre, t);
    ch.y = v.tyre_y(ch.tyre);
    const double speed = v.speed_at(t);
    ch.x_rate = v.direction * speed;
    const bool on = !deck_.lines.empty() && ch.x >= deck_.x_start && ch.x <= deck_.x_end;
    const auto col = static_cast<Eigen::Index>(i);
    auto pw = powers_.segment(4 * col, 4);
    if (on) {
      Interval& iv = interval_[i];
      if (!(ch.x >= iv.x_lo && ch.x <= iv.x_hi)) locate(i);
      const double h = iv.x_hi - iv.x_lo;
      const auto C = coeff_.middleCols(4 * col, 4);
      if (h > 0) {
        const double s = (ch.x - iv.x_lo) / h;
        pw << 1.0, s, s * s, s * s * s;
        // Horner's rule on U(s) = C0 + s C1 + s^2 C2 + s^3 C3 and its x derivative; with
        // `products`, U's dots with d, v, a in the same sweep (modal_kernels.h).
        if (products) {
          // dU/dx = (dU/ds) / h: the slope's product comes from the same sweep, so the
          // slope row itself is never stored (only a chunk of it, inside the kernel). The rows of
          // all channels are swept together after this loop (one pass over the modes for every
          // channel).
          row_s_[i] = s;
          horner_channel_.push_back(static_cast<int>(i));
        } else {
          U_.col(col) = C.col(0) + s * (C.col(1) + s * (C.col(2) + s * C.col(3)));
          if (with_slope)
            dU_.col(col) = (C.col(1) + s * (2.0 * C.col(2) + (3.0 * s) * C.col(3))) / h;
        }
      } else {
        pw << 1.0, 0.0, 0.0, 0.0;
        U_.col(col) = C.col(0);
        dU_.col(col).setZero();
      }
    } else if (ch.on_deck) {
      U_.col(col).setZero();
      dU_.col(col).setZero();
      pw.setZero();
      coeff_.middleCols(4 * col, 4).setZero();
      interval_[i] = Interval{};
      moved_[i] = 1;
    }
    for (int k = 0; k < (products ? members : 0); ++k) {
      const RowProducts& pk = products[k];
      if (!on) {
        // Off the deck U is zero: so are its products (no pass over the modes).
        pk.ud[i] = pk.uv[i] = pk.ua[i] = 0.0;
        if (pk.us) pk.us[i] = 0.0;
      } else if (!(interval_[i].x_hi > interval_[i].x_lo)) {
        // At a beam end (rare): U is constant, plain dots.
        const Eigen::Index nb = nb_;
        const auto u = U_.col(col).head(nb);
        pk.ud[i] = u.dot(Eigen::Map<const Vector>(pk.d, nb));
        pk.uv[i] = u.dot(Eigen::Map<const Vector>(pk.v, nb));
        pk.ua[i] = u.dot(Eigen::Map<const Vector>(pk.a, nb));
        if (pk.us) pk.us[i] = 0.0;  // U is constant: no slope
      }
    }
    ch.on_deck = on;
    read_road(ch);
  }
  if (!products) return;
  if (members > 1) {
    sweep_shared(with_slope, products, members, blocks);
    return;
  }
  // Sixteen rows per sweep (the rows' running sums live on the stack).
  constexpr std::size_t kRows = 16;
  kernels::HornerRow rows[kRows];
  for (std::size_t r0 = 0; r0 < horner_channel_.size(); r0 += kRows) {
    const std::size_t r1 = std::min(horner_channel_.size(), r0 + kRows);
    for (std::size_t r = r0; r < r1; ++r) {
      const int i = horner_channel_[r];
      rows[r - r0] =
          horner_row(coeff_, U_, i, row_s_[static_cast<std::size_t>(i)], row_dots_.data() + 4 * i);
    }
    kernels::horner_dots_many(static_cast<int>(nb_), static_cast<int>(r1 - r0), rows, products->d,
                              products->v, products->a, with_slope);
  }
  for (const int i : horner_channel_) {
    const Interval& iv = interval_[static_cast<std::size_t>(i)];
    store_dots(row_dots_.data() + 4 * i, iv.x_hi - iv.x_lo, with_slope, *products, i);
  }
}

void TyreChannels::accept(double t, const Vector& force) {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const auto& ch = channels_[i];
    if (!ch.vertical) continue;
    const int flat = ch.flat_tyre;
    const bool on = active_[flat] != 0;
    auto& st = tyre_states_[ch.vehicle][ch.tyre];
    st.in_contact = on;
    st.vertical_force = on ? ch.preload + force[static_cast<Eigen::Index>(i)] : 0.0;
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

void TyreChannels::sweep_shared(bool with_slope, const RowProducts* products, int members,
                                const double* blocks) {
  const auto m = static_cast<std::size_t>(members);
  member_d_.resize(m);
  member_v_.resize(m);
  member_a_.resize(m);
  member_dots_.resize(4 * m * channels_.size());
  for (std::size_t k = 0; k < m; ++k) {
    member_d_[k] = products[k].d;
    member_v_[k] = products[k].v;
    member_a_[k] = products[k].a;
  }
  // Sixteen rows per call, as update() sweeps them for one run; row r's dots of member k at
  // member_dots_[4 (r members + k)].
  constexpr std::size_t kRows = 16;
  kernels::HornerRow rows[kRows];
  for (std::size_t r0 = 0; r0 < horner_channel_.size(); r0 += kRows) {
    const std::size_t r1 = std::min(horner_channel_.size(), r0 + kRows);
    for (std::size_t r = r0; r < r1; ++r) {
      const int i = horner_channel_[r];
      rows[r - r0] = horner_row(coeff_, U_, i, row_s_[static_cast<std::size_t>(i)], nullptr);
    }
    kernels::horner_dots_shared(static_cast<int>(nb_), static_cast<int>(r1 - r0), rows, members,
                                member_d_.data(), member_v_.data(), member_a_.data(),
                                member_dots_.data() + 4 * r0 * m, with_slope, blocks);
  }
  for (std::size_t r = 0; r < horner_channel_.size(); ++r) {
    const int i = horner_channel_[r];
    const Interval& iv = interval_[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < m; ++k)
      store_dots(member_dots_.data() + 4 * (r * m + k), iv.x_hi - iv.x_lo, with_slope, products[k],
                 i);
  }
}

}  // namespace vbi::coupling
