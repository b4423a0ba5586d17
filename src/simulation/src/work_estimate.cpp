#include "vbi/simulation/work_estimate.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "vbi/core/error.h"

namespace vbi::simulation {

namespace {

// Highest natural frequency of the vehicle standing on a rigid deck (Hz): the body
// matrices plus every tyre spring, K + sum kz bz bz^T, against M. The coupled system's
// highest vehicle frequency is of this order, and run_case.cpp resolves it.
double rigid_deck_frequency_hz(const VehicleSpec& v) {
  if (v.model.moving_force) return 0.0;
  const vehicle::AssembledVehicle av = vehicle::assemble(v.model);
  if (av.M.rows() == 0) return 0.0;
  Eigen::MatrixXd K = av.K;
  for (std::size_t t = 0; t < v.model.tyres.size() && t < av.bz.size(); ++t)
    if (av.bz[t].size() == K.rows()) K += v.model.tyres[t].kz * av.bz[t] * av.bz[t].transpose();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, av.M, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) return 0.0;
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff())) / (2.0 * std::numbers::pi);
}

int vehicle_dofs(const CaseSpec& spec) {
  int n = 0;
  for (const auto& v : spec.vehicles)
    for (const auto& b : v.model.bodies) n += static_cast<int>(b.dofs.size());
  return n;
}

int history_columns(const CaseSpec& spec) {
  int n = 1 + 3 * static_cast<int>(spec.bridge->probes.size());
  for (const auto& v : spec.vehicles) n += 2 + static_cast<int>(v.model.tyres.size());
  return n;
}

WorkEstimate finish(const CaseSpec& spec, double steps, double bridge_dofs, bool lower) {
  const auto& a = spec.analysis;
  WorkEstimate e;
  e.lower_bound = lower;
  e.steps = std::max(1.0, steps);
  e.dofs = bridge_dofs + vehicle_dofs(spec);
  const double rows = e.steps / std::max(1, a.output_every);
  const double frames = spec.render.enabled ? crossing_time_s(spec) * spec.render.fps + 1.0 : 0.0;
  e.stored = rows * history_columns(spec) + frames * e.dofs;
  e.total = e.steps * std::max(1, spec.monte_carlo.realisations) * e.dofs + e.stored;
  return e;
}

}  // namespace

// Time for the last tyre of the slowest vehicle to leave the deck, plus the tail (s);
// the same geometry as run_case.cpp's pass_time.
double crossing_time_s(const CaseSpec& spec) {
  const auto& deck = spec.bridge->deck;
  const double length = deck.x_end - deck.x_start;
  double t = 0;
  for (const auto& v : spec.vehicles) {
    if (!(v.speed_m_s > 0)) continue;
    double rear = 0;  // how far the last tyre is behind the reference point
    for (const auto& ty : v.model.tyres) rear = std::max(rear, -ty.position.x());
    t = std::max(t, (length - v.start_m + rear) / v.speed_m_s);
  }
  return t + spec.analysis.tail_s;
}

WorkEstimate estimate_work(const CaseSpec& spec) {
  const auto& a = spec.analysis;
  const double t = crossing_time_s(spec);
  double dt = a.dt_s;
  if (!(dt > 0)) {
    double f = 0;
    for (const auto& v : spec.vehicles) f = std::max(f, rigid_deck_frequency_hz(v));
    dt = f > 0 ? 1.0 / (a.steps_per_period * f) : t;
  }
  // Before the modal analysis the bridge has at least the requested modes.
  const double bridge = a.representation == Representation::kModal ? std::max(1, a.modes) : 1;
  return finish(spec, t / dt, bridge, true);
}

WorkEstimate estimate_work(const CaseSpec& spec, double steps, int bridge_dofs) {
  return finish(spec, steps, bridge_dofs, false);
}

void check_work(const CaseSpec& spec, const WorkEstimate& e) {
  const auto& a = spec.analysis;
  const char* at_least = e.lower_bound ? "at least " : "";
  const int n = std::max(1, spec.monte_carlo.realisations);
  if (e.total > a.max_work)
    throw InputError(a.work_where, a.work_key,
                     fmt::format("case \"{}\" would take {}{:.3g} DOF-steps ({:.3g} time steps x "
                                 "{} realisation{} x {:g} DOFs + {:.3g} stored values), more than "
                                 "analysis.max_work = {:g}; check the speed and dt_s, or raise "
                                 "analysis.max_work",
                                 spec.name, at_least, e.total, e.steps, n, n > 1 ? "s" : "", e.dofs,
                                 e.stored, a.max_work));
  if (e.stored > a.max_stored_values)
    throw InputError(a.work_where, a.work_key,
                     fmt::format("case \"{}\" would hold {}{:.3g} output values in memory "
                                 "({:.3g} time steps; history rows every {} step{}), more than "
                                 "analysis.max_stored_values = {:g}; raise analysis.output_every "
                                 "or analysis.max_stored_values",
                                 spec.name, at_least, e.stored, e.steps, a.output_every,
                                 a.output_every > 1 ? "s" : "", a.max_stored_values));
}

}  // namespace vbi::simulation
