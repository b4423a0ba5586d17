#include "vbi/simulation/run_case.h"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "envelope_kernels.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/coupling/full_bridge.h"
#include "vbi/coupling/modal_bridge.h"
#include "vbi/coupling/quasi_static.h"
#include "vbi/coupling/vbi_group.h"
#include "vbi/fem/mode_cache.h"
#include "vbi/road/sampled.h"
#include "vbi/simulation/motion_input.h"
#include "vbi/simulation/work_estimate.h"

namespace vbi::simulation {

namespace {

// Spacing (m) of the roughness tables: the inverse FFT's grid is the power of two at or below
// it (tabulate_by_fft), 2 cm keeping the Hermite error far below a micrometre (sampled.h).
constexpr double kRoadSpacing = 0.02;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Modal damping ratios and Rayleigh coefficients that give them, one definition for both forms.
struct Damping {
  double a0 = 0, a1 = 0;
  bool rayleigh = false;
  double ratio = 0;
};

Damping resolve_damping(const AnalysisSpec& a, const fem::ModalResult& modes, int used) {
  Damping d;
  d.ratio = a.damping.ratio;
  double f1 = 0, f2 = 0;
  if (a.damping.rayleigh_hz) {
    std::tie(f1, f2) = *a.damping.rayleigh_hz;
  } else if (a.representation == Representation::kFull && used > 0) {
    // The full form needs a damping matrix: Rayleigh through the first and the highest retained
    // mode.
    f1 = modes.frequency_hz[0];
    f2 = modes.frequency_hz[used - 1];
    if (!(f2 > f1 * 1.01)) f2 = 10.0 * f1;
  } else {
    return d;
  }
  if (d.ratio > 0) {
    Eigen::Vector2d c = fem::rayleigh_coefficients(f1, d.ratio, f2, d.ratio);
    d.a0 = c[0];
    d.a1 = c[1];
  }
  d.rayleigh = true;
  return d;
}

// Time for the vehicle's last tyre to leave the deck. A vehicle that comes to rest before
// that ends its part of the run `settle_s` after it stops (docs/vehicle-motion.md).
double pass_time(const coupling::VehicleInstance& v, const fem::Deck& deck, double settle_s) {
  double t_max = 0;
  for (std::size_t k = 0; k < v.model.tyres.size(); ++k) {
    double x0 = v.tyre_x(k, 0.0);
    double exit = v.direction > 0 ? deck.x_end : deck.x_start;
    double need = (exit - x0) * v.direction;
    if (need <= 0) continue;
    double t = v.time_to_travel(need);
    if (!std::isfinite(t)) return v.motion.stop_time() + settle_s;
    t_max = std::max(t_max, t);
  }
  return t_max;
}

}  // namespace

std::vector<double> deck_positions(const CaseSpec& spec) {
  // Tyres (TyreChannels: lane_y + direction * tyre y), probes, and the first lane (the
  // envelopes' DeckLine and the deck-modes CSV; 0 without vehicles).
  std::vector<double> y{spec.vehicles.empty() ? 0.0 : spec.vehicles.front().lane_y};
  for (const auto& v : spec.vehicles)
    for (const auto& t : v.model.tyres) y.push_back(v.lane_y + v.direction * t.position.y());
  for (const auto& p : spec.bridge->probes) y.push_back(p.y);
  return y;
}

fem::AssembledModel assemble_bridge(const CaseSpec& spec) {
  const auto& bridge = *spec.bridge;
  fem::validate_deck(bridge.model, bridge.deck);
  return fem::assemble(bridge.model);
}

std::shared_ptr<const BridgeAnalysis> analyse_bridge(const CaseSpec& spec,
                                                     const std::filesystem::path& mode_cache,
                                                     const ShapeScope& scope) {
  return analyse_bridge(spec, assemble_bridge(spec), mode_cache, scope);
}

std::shared_ptr<const BridgeAnalysis> analyse_bridge(const CaseSpec& spec,
                                                     fem::AssembledModel system,
                                                     const std::filesystem::path& mode_cache,
                                                     const ShapeScope& scope) {
  const auto& bridge = *spec.bridge;
  auto r = std::make_shared<BridgeAnalysis>();
  r->system = std::move(system);
  const auto& a = spec.analysis;

  const fem::ModalSelection selection{a.modes, a.max_frequency_hz};
  std::optional<fem::ModeCache> cache;
  if (!mode_cache.empty()) cache.emplace(mode_cache);
  // The modal form keeps only the rows its runs read: those of the deck lines under its
  // tyres, probes and envelopes, or every DOF's for frames (issue 11: memory stays
  // bounded). The full form keeps the deck rows of the first modes (deck-modes CSV).
  fem::ShapeSelection shapes;
  shapes.matrices = false;
  if (a.representation == Representation::kModal && scope.every_dof) {
    shapes.dofs.resize(static_cast<std::size_t>(r->system.full_size()));
    for (int i = 0; i < r->system.full_size(); ++i) shapes.dofs[static_cast<std::size_t>(i)] = i;
  } else {
    std::vector<double> y = deck_positions(spec);
    y.insert(y.end(), scope.deck_y.begin(), scope.deck_y.end());
    shapes.dofs = fem::deck_dofs(bridge.model, bridge.deck, y);
  }
  r->modes =
      fem::selected_modes(bridge.model, r->system, selection, cache ? &*cache : nullptr, shapes);
  r->modes_used = fem::retained_mode_count(r->modes, selection);
  const int used = r->modes_used;
  Damping damping = resolve_damping(a, r->modes, used);
  const double f_high = r->modes.frequency_hz[used - 1];
  if (a.representation == Representation::kModal) {
    const Eigen::VectorXd omega = r->modes.omega.head(used);
    Eigen::VectorXd zeta = damping.rayleigh
                               ? coupling::rayleigh_modal_damping(omega, damping.a0, damping.a1)
                               : Eigen::VectorXd::Constant(used, damping.ratio);
    // The retained modes' rows go to the bridge, the analysis keeps those of the first
    // modes for the deck-modes CSV (kDeckModes): both share one storage, no copy.
    const Eigen::Index keep = std::min<Eigen::Index>(kDeckModes, r->modes.omega.size());
    fem::ModeRows rows = r->modes.rows.leading(used);
    r->modes.rows = r->modes.rows.leading(keep);
    r->bridge = std::make_unique<coupling::ModalBridge>(std::move(rows), omega, zeta,
                                                        r->modes.max_translation.head(used));
  } else {
    r->bridge = std::make_unique<coupling::FullBridge>(r->system, damping.a0, damping.a1, f_high);
    const Eigen::Index keep = std::min<Eigen::Index>(kDeckModes, r->modes.omega.size());
    r->modes.rows = r->modes.rows.compact(keep);
  }
  return r;
}

bool same_bridge_analysis(const CaseSpec& a, const CaseSpec& b) {
  const AnalysisSpec& x = a.analysis;
  const AnalysisSpec& y = b.analysis;
  return a.bridge == b.bridge && x.representation == y.representation && x.modes == y.modes &&
         x.max_frequency_hz == y.max_frequency_hz && x.damping.ratio == y.damping.ratio &&
         x.damping.rayleigh_hz == y.damping.rayleigh_hz;
}

PreparedCase::PreparedCase(const CaseSpec& spec, const std::filesystem::path& mode_cache,
                           const ShapeScope& scope)
    : PreparedCase(spec, analyse_bridge(spec, mode_cache, scope)) {}

PreparedCase::PreparedCase(const CaseSpec& spec, std::shared_ptr<const BridgeAnalysis> analysis)
    : spec_(spec), analysis_(std::move(analysis)) {
  const auto& bridge = *spec.bridge;
  const auto& a = spec.analysis;
  const fem::ModalResult& modes = analysis_->modes;
  const coupling::BridgeRepresentation& representation = *analysis_->bridge;
  const double f_high = modes.frequency_hz[analysis_->modes_used - 1];

  for (const auto& vs : spec.vehicles) {
    coupling::VehicleInstance vi;
    vi.name = vs.name;
    vi.model = vs.model;
    vi.assembled = vehicle::assemble(vs.model);
    vi.speed = vs.speed_m_s;
    vi.motion = motion_of(vs);
    vi.direction = vs.direction;
    vi.lane_y = vs.lane_y;
    vi.start_x =
        vs.direction > 0 ? bridge.deck.x_start + vs.start_m : bridge.deck.x_end - vs.start_m;
    vehicles_.push_back(std::move(vi));
  }

  // The envelopes' stations: those of the deck-modes CSV (docs/results-format.md).
  deck_line_ = DeckLine(bridge.model, bridge.deck, representation,
                        spec.vehicles.empty() ? 0.0 : spec.vehicles.front().lane_y, 201);

  // Time step from the highest frequency the run must resolve: retained bridge modes and vehicle
  // modes.
  coupling::VbiSystem probe_system(bridge.model, bridge.deck, representation, vehicles_, nullptr);
  double f_resolve = std::max(f_high, probe_system.highest_vehicle_frequency_hz());
  double dt_auto = 1.0 / (a.steps_per_period * f_resolve);
  dt_ = a.dt_s > 0 ? a.dt_s : dt_auto;
  if (a.dt_s > 0 && a.dt_s > 1.0 / (10.0 * f_resolve))
    log::warn(
        "{}: analysis.dt_s = {:g} s under-resolves the highest retained frequency {:.2f} Hz (fewer "
        "than 10 "
        "steps per period); {:.3g} s would resolve it",
        spec.name, a.dt_s, f_resolve, dt_auto);
  if (!a.newmark.unconditionally_stable() &&
      2.0 * std::numbers::pi * f_resolve * dt_ > a.newmark.critical_omega_dt())
    log::warn(
        "{}: Newmark beta = {:g}, gamma = {:g} is only conditionally stable and dt = {:g} s "
        "exceeds its limit",
        spec.name, a.newmark.beta, a.newmark.gamma, dt_);
  // A vehicle stopping on the bridge: two periods of the first mode for the deck's rebound.
  const double settle_s = 2.0 / modes.frequency_hz[0];
  double t_end = 0;
  for (const auto& v : vehicles_) t_end = std::max(t_end, pass_time(v, bridge.deck, settle_s));
  if (!(t_end > 0))
    throw InputError("no vehicle reaches the end of the deck: check start_m and direction");
  t_end += a.tail_s;
  const double steps = std::ceil(t_end / dt_ - 1e-9);
  check_work(spec, estimate_work(spec, steps, representation.size()));  // the real figure, unsolved
  steps_ = std::max<long>(1, std::lround(steps));

  if (a.quasi_static) {
    // The same vehicles crossing without inertia on a smooth road, sampled finely enough
    // (a few cm of travel) that the minimum is not missed.
    std::vector<double> times;
    double v_max = 0;
    for (const auto& v : vehicles_)
      v_max = std::max(v_max, v.motion.empty() ? v.speed : v.motion.max_speed(end_time_s()));
    const double dt_qs = 0.02 / v_max;
    for (double t = 0; t <= end_time_s(); t += dt_qs) times.push_back(t);
    for (const auto& p : bridge.probes) {
      auto w = fem::deck_point_weights(bridge.model, bridge.deck, p.x, p.y);
      if (!w.on_deck) continue;  // reported when the run records the probe
      coupling::InfluenceLine line(bridge.model, analysis_->system, bridge.deck, w.vertical);
      auto hist = coupling::quasi_static_history(line, vehicles_, times);
      static_min_[p.name] = *std::min_element(hist.begin(), hist.end());
    }
  }
}

unsigned PreparedCase::base_seed() const {
  return spec_.road.roughness ? spec_.road.roughness->seed : 0u;
}

std::pair<double, double> PreparedCase::road_stretch() const {
  // Over the stretch the tyres travel (a few metres beyond).
  double x0 = 1e300, x1 = -1e300;
  for (const auto& v : vehicles_)
    for (std::size_t k = 0; k < v.model.tyres.size(); ++k)
      for (double t : {0.0, end_time_s()}) {
        x0 = std::min(x0, v.tyre_x(k, t));
        x1 = std::max(x1, v.tyre_x(k, t));
      }
  return {x0 - 5.0, x1 + 5.0};
}

void PreparedCase::share_road_tables(std::shared_ptr<road::FftProfileCache> tables,
                                     const std::vector<unsigned>& seeds) {
  road_tables_ = std::move(tables);
  const auto& r = spec_.road;
  if (!road_tables_ || !r.profile_csv.empty() || !r.roughness) return;
  const auto [x0, x1] = road_stretch();
  for (const unsigned seed : seeds) {
    road::RoughnessSpec rs = *r.roughness;
    rs.seed = seed;
    road_tables_->reserve(rs, x0, x1, kRoadSpacing);
  }
}

std::shared_ptr<const road::Profile> PreparedCase::road(unsigned seed) const {
  const auto& r = spec_.road;
  std::shared_ptr<const road::Profile> rough;
  if (!r.profile_csv.empty()) {
    rough = road::read_profile_csv(r.profile_csv);
  } else if (r.roughness) {
    road::RoughnessSpec rs = *r.roughness;
    rs.seed = seed;
    const auto [x0, x1] = road_stretch();
    // Tabulated once per realisation by inverse FFTs (exact samples at <= 2 cm), then
    // read by Hermite interpolation: no harmonic sums in the time loop. A study's cases
    // share the tables of equal seeds (share_road_tables).
    if (road_tables_)
      rough = road_tables_->get(rs, x0, x1, kRoadSpacing);
    else
      rough =
          road::tabulate_by_fft(std::make_shared<road::HarmonicProfile>(rs), x0, x1, kRoadSpacing);
  }
  if (!rough && r.features.empty()) return nullptr;
  return std::make_shared<road::RoadSurface>(rough, r.features, r.patch_length_m);
}

namespace {

// The run's outputs are three subscriptions to the time loop, each with its own cadence:
// the maxima see every step, the history and the frames every k-th.

class MaximaObserver : public integration::StepObserver {
 public:
  MaximaObserver(const coupling::VbiSystem& sys, const Eigen::MatrixXd& probe_rows,
                 std::vector<ProbeMaxima>& probes, std::vector<VehicleOutcome>& vehicles,
                 const std::function<void(long)>& progress)
      : sys_(sys), rows_(probe_rows), probes_(probes), vehicles_(vehicles), progress_(progress) {
    w_.resize(rows_.cols());
    v_.resize(rows_.cols());
    a_.resize(rows_.cols());
  }
  void on_step(const integration::StepState& s) override {
    const int nb = sys_.bridge_size();
    const auto probes = rows_.cols();
    assert(rows_.rows() == nb);
    kernels::probe_products(nb, static_cast<int>(probes), rows_.data(), rows_.outerStride(),
                            s.d.data(), s.v.data(), s.a.data(), w_.data(), v_.data(), a_.data());
    last_step_ = s.step;
    for (std::size_t p = 0; p < probes_.size(); ++p) {
      const auto i = static_cast<Eigen::Index>(p);
      auto& m = probes_[p];
      m.deflection_min_m = std::min(m.deflection_min_m, w_[i]);
      m.deflection_max_m = std::max(m.deflection_max_m, w_[i]);
      m.velocity_absmax_m_s = std::max(m.velocity_absmax_m_s, std::abs(v_[i]));
      m.acceleration_absmax_m_s2 = std::max(m.acceleration_absmax_m_s2, std::abs(a_[i]));
    }
    const auto& vehicles = sys_.vehicles();
    for (std::size_t k = 0; k < vehicles.size(); ++k) {
      const int dof = vehicles[k].assembled.main_body_vertical_dof;
      if (dof < 0) continue;
      // Every step counts, the first included: the vehicle starts in equilibrium on the
      // road, so there is no set-down transient to leave out.
      const double acc = s.a[sys_.vehicle_offset(k) + dof];
      vehicles_[k].body_vertical_acceleration_absmax_m_s2 =
          std::max(vehicles_[k].body_vertical_acceleration_absmax_m_s2, std::abs(acc));
    }
    if (progress_) progress_(s.step);
  }
  /// Probe deflection, velocity and acceleration (per probe) of `step`, if that is the last
  /// step seen; else null.
  const Eigen::VectorXd* probe_values(long step, int quantity) const {
    if (step != last_step_) return nullptr;
    return quantity == 0 ? &w_ : (quantity == 1 ? &v_ : &a_);
  }

 private:
  const coupling::VbiSystem& sys_;
  const Eigen::MatrixXd& rows_;  ///< bridge size x probes
  std::vector<ProbeMaxima>& probes_;
  std::vector<VehicleOutcome>& vehicles_;
  const std::function<void(long)>& progress_;
  Eigen::VectorXd w_, v_, a_;
  long last_step_ = -1;
};

class HistoryObserver : public integration::StepObserver {
 public:
  /// `maxima`: the observer that already formed this step's probe values (notified first on
  /// every step), or null.
  HistoryObserver(const coupling::VbiSystem& sys, const Eigen::MatrixXd& probe_rows,
                  const MaximaObserver* maxima, History& history)
      : sys_(sys), rows_(probe_rows), maxima_(maxima), history_(history) {}
  void on_step(const integration::StepState& s) override {
    const int nb = sys_.bridge_size();
    std::vector<double> row;
    row.reserve(history_.columns.size());
    row.push_back(s.t);
    // The probe columns are the maxima's products of this step, by index: not formed twice.
    const Eigen::VectorXd* formed[3] = {nullptr, nullptr, nullptr};
    if (maxima_)
      for (int q = 0; q < 3; ++q) formed[q] = maxima_->probe_values(s.step, q);
    const Eigen::VectorXd* state[3] = {&s.d, &s.v, &s.a};
    for (Eigen::Index p = 0; p < rows_.cols(); ++p)
      for (int q = 0; q < 3; ++q)
        row.push_back(formed[q] ? (*formed[q])[p] : rows_.col(p).dot(state[q]->head(nb)));
    const auto& vehicles = sys_.vehicles();
    for (std::size_t k = 0; k < vehicles.size(); ++k) {
      const int dof = vehicles[k].assembled.main_body_vertical_dof;
      const int o = sys_.vehicle_offset(k);
      row.push_back(dof >= 0 ? s.d[o + dof] : 0.0);
      row.push_back(dof >= 0 ? s.a[o + dof] : 0.0);
      for (const auto& tyre : sys_.tyre_states()[k]) row.push_back(tyre.vertical_force);
    }
    history_.rows.push_back(std::move(row));
  }

 private:
  const coupling::VbiSystem& sys_;
  const Eigen::MatrixXd& rows_;
  const MaximaObserver* maxima_;
  History& history_;
};

class FrameObserver : public integration::StepObserver {
 public:
  FrameObserver(const coupling::VbiSystem& sys, std::vector<FrameRecord>& frames)
      : sys_(sys), frames_(frames) {}
  void on_step(const integration::StepState& s) override {
    FrameRecord f;
    f.t = s.t;
    f.bridge = s.d.head(sys_.bridge_size());
    const auto& vehicles = sys_.vehicles();
    for (std::size_t k = 0; k < vehicles.size(); ++k)
      f.vehicles.push_back(s.d.segment(sys_.vehicle_offset(k), vehicles[k].assembled.size()));
    frames_.push_back(std::move(f));
  }

 private:
  const coupling::VbiSystem& sys_;
  std::vector<FrameRecord>& frames_;
};

}  // namespace

namespace {

// One realisation's result and the observers that fill it, for a run of its own or a member
// of a lockstep group. The observers refer to the record's members: it is never moved.
class RunRecord {
 public:
  RunRecord(const PreparedCase& prep, unsigned seed, const RunOptions& options,
            const coupling::VbiSystem& sys)
      : prep_(prep), options_(options) {
    const auto& spec = prep.spec();
    const auto& bridge = *spec.bridge;
    out_.seed = seed;
    out_.dt_s = prep.dt_s();
    out_.steps = prep.steps();
    // Probe rows by index: one column of bridge weights per probe, in scene order.
    probe_rows_.resize(prep.bridge().size(), static_cast<Eigen::Index>(bridge.probes.size()));
    maxima_.resize(bridge.probes.size());
    for (std::size_t p = 0; p < bridge.probes.size(); ++p) {
      const auto& probe = bridge.probes[p];
      auto w = fem::deck_point_weights(bridge.model, bridge.deck, probe.x, probe.y);
      if (!w.on_deck)
        throw InputError(fmt::format("probe \"{}\" at x = {:g} m lies off the deck [{:g}, {:g}] m",
                                     probe.name, probe.x, bridge.deck.x_start, bridge.deck.x_end));
      probe_rows_.col(static_cast<Eigen::Index>(p)) = prep.bridge().project(w.vertical);
      maxima_[p].deflection_min_m = std::numeric_limits<double>::infinity();
      maxima_[p].deflection_max_m = -std::numeric_limits<double>::infinity();
    }
    for (const auto& v : prep.vehicles()) out_.vehicles.push_back({v.name, 0.0, 0, {}});

    auto& cols = out_.history.columns;
    cols.push_back("t_s");
    for (const auto& p : bridge.probes)
      for (const char* q : {"w_m", "v_m_s", "a_m_s2"})
        cols.push_back(fmt::format("{}.{}", p.name, q));
    for (const auto& v : prep.vehicles()) {
      cols.push_back(v.name + ".body_z_m");
      cols.push_back(v.name + ".body_a_m_s2");
      for (const auto& t : v.model.tyres)
        cols.push_back(fmt::format("{}.{}.force_N", v.name, t.name));
    }

    maxima_obs_.emplace(sys, probe_rows_, maxima_, out_.vehicles, options_.on_step);
    history_obs_.emplace(sys, probe_rows_, &*maxima_obs_, out_.history);
    frame_obs_.emplace(sys, out_.frames);
    const long history_every = std::max<long>(1, spec.analysis.output_every);
    const bool envelope = options_.record_history && options_.record_envelope;
    if (envelope)
      envelope_obs_.emplace(prep.deck_line(), prep.bridge().size(), history_every, out_.envelope);
    // History rows and frames fall on multiples of their cadence only (no extra last row).
    subs_.push_back({&*maxima_obs_, 1, true});
    if (options_.record_history) subs_.push_back({&*history_obs_, history_every, false});
    if (envelope_obs_) subs_.push_back({&*envelope_obs_, history_every, false});
    if (options_.frame_rate > 0)
      subs_.push_back({&*frame_obs_,
                       std::max<long>(1, std::lround(1.0 / (options_.frame_rate * prep.dt_s()))),
                       false});
  }
  RunRecord(const RunRecord&) = delete;
  RunRecord& operator=(const RunRecord&) = delete;

  const std::vector<integration::Subscription>& subscriptions() const { return subs_; }

  /// The result once the run has ended.
  RealisationResult finish(const coupling::VbiSystem& sys) {
    const auto& bridge = *prep_.spec().bridge;
    if (envelope_obs_) envelope_obs_->finish();
    out_.unsettled_contact_steps = sys.unsettled_steps();
    for (std::size_t k = 0; k < out_.vehicles.size(); ++k)
      for (const auto& loss : sys.contact_losses())
        if (loss.vehicle == out_.vehicles[k].name) {
          out_.vehicles[k].events.push_back(loss);
          ++out_.vehicles[k].contact_losses;
        }
    for (std::size_t p = 0; p < bridge.probes.size(); ++p) {
      ProbeMaxima& m = maxima_[p];
      auto it = prep_.static_minima().find(bridge.probes[p].name);
      m.deflection_static_min_m = it != prep_.static_minima().end() ? it->second : kNaN;
      m.daf = it != prep_.static_minima().end() && it->second < 0 ? m.deflection_min_m / it->second
                                                                  : kNaN;
      out_.probes[bridge.probes[p].name] = m;
    }
    return std::move(out_);
  }

 private:
  const PreparedCase& prep_;
  RunOptions options_;  ///< a copy: the maxima observer refers to its on_step
  RealisationResult out_;
  Eigen::MatrixXd probe_rows_;
  std::vector<ProbeMaxima> maxima_;
  std::optional<MaximaObserver> maxima_obs_;
  std::optional<HistoryObserver> history_obs_;
  std::optional<FrameObserver> frame_obs_;
  std::optional<EnvelopeObserver> envelope_obs_;
  std::vector<integration::Subscription> subs_;
};

// The start of every run: the bridge at rest, the vehicles in equilibrium on the road at t = 0.
Eigen::VectorXd initial_displacement(const coupling::VbiSystem& sys) {
  Eigen::VectorXd d0 = Eigen::VectorXd::Zero(sys.size());
  Eigen::VectorXd xv = sys.equilibrium_state(0.0);
  if (xv.size() > 0) d0.tail(xv.size()) = xv;
  return d0;
}

}  // namespace

RealisationResult run_realisation(const PreparedCase& prep, unsigned seed,
                                  const RunOptions& options) {
  const auto& spec = prep.spec();
  const auto& bridge = *spec.bridge;
  coupling::VbiSystem sys(bridge.model, bridge.deck, prep.bridge(), prep.vehicles(),
                          prep.road(seed));
  RunRecord record(prep, seed, options, sys);
  const int n = sys.size();
  integration::integrate(sys, spec.analysis.newmark, {0.0, prep.dt_s(), prep.steps()},
                         initial_displacement(sys), Eigen::VectorXd::Zero(n),
                         record.subscriptions());
  return record.finish(sys);
}

std::vector<RealisationResult> run_realisations(const PreparedCase& prep,
                                                const std::vector<unsigned>& seeds,
                                                const std::vector<RunOptions>& options) {
  if (options.size() != seeds.size())
    throw Error("run_realisations: one set of run options per seed");
  std::vector<RealisationResult> results;
  // Lockstep only pays where the rows are evaluated by the channels (the modal form); the
  // full form's runs, and a single one, go on their own.
  if (seeds.size() < 2 || dynamic_cast<const coupling::ModalBridge*>(&prep.bridge()) == nullptr) {
    for (std::size_t k = 0; k < seeds.size(); ++k)
      results.push_back(run_realisation(prep, seeds[k], options[k]));
    return results;
  }
  const auto& spec = prep.spec();
  const auto& bridge = *spec.bridge;
  std::vector<std::shared_ptr<const road::Profile>> roads;
  std::vector<std::string> names;
  for (const unsigned seed : seeds) {
    roads.push_back(prep.road(seed));
    names.push_back(fmt::format("the realisation of road seed {}", seed));
  }
  coupling::VbiGroup group(bridge.model, bridge.deck, prep.bridge(), prep.vehicles(), roads,
                           std::move(names));
  std::vector<std::unique_ptr<RunRecord>> records;
  std::vector<std::vector<integration::Subscription>> subs;
  std::vector<Eigen::VectorXd> d0, v0;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    const coupling::VbiSystem& sys = group.member(static_cast<int>(k));
    records.push_back(std::make_unique<RunRecord>(prep, seeds[k], options[k], sys));
    subs.push_back(records.back()->subscriptions());
    d0.push_back(initial_displacement(sys));
    v0.push_back(Eigen::VectorXd::Zero(sys.size()));
  }
  const std::vector<std::exception_ptr> errors = integration::integrate_lockstep(
      group, spec.analysis.newmark, {0.0, prep.dt_s(), prep.steps()}, std::move(d0), std::move(v0),
      subs);
  // As runs of their own in seed order would: the first realisation that failed is reported.
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  for (std::size_t k = 0; k < seeds.size(); ++k)
    results.push_back(records[k]->finish(group.member(static_cast<int>(k))));
  return results;
}

}  // namespace vbi::simulation
