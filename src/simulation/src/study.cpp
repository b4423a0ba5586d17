#include "vbi/simulation/study.h"

#include <fmt/compile.h>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <exception>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "csv_number.h"
#include "dft.h"
#include "vbi/core/atomic_file.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/core/progress.h"
#include "vbi/core/threads.h"
#include "vbi/core/version.h"
#include "vbi/fem/deck.h"
#include "vbi/fem/interpolation.h"
#include "vbi/fem/mode_cache.h"
#include "vbi/fem/vtk.h"
#include "vbi/simulation/comfort.h"
#include "vbi/simulation/comparison.h"
#include "vbi/simulation/outputs.h"
#include "vbi/simulation/sweep.h"
#include "vbi/simulation/task_io.h"
#include "vbi/simulation/weight_scaling.h"

namespace vbi::simulation {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

fmt::memory_buffer write_history_csv(const History& h) {
  // Formatted in place into one buffer, sized once for the usual values (a "{:.9g}" value
  // and its comma take at most 16 characters) and written from there: growing it by
  // doubling and copying it out to a string touched three times the file's size in fresh
  // pages (issue 11).
  fmt::memory_buffer out;
  std::size_t header = 0;
  for (const auto& c : h.columns) header += c.size() + 1;
  out.reserve(header + h.rows.size() * (16 * h.columns.size() + 1));
  for (std::size_t i = 0; i < h.columns.size(); ++i)
    fmt::format_to(std::back_inserter(out), "{}{}", i ? "," : "", h.columns[i]);
  out.push_back('\n');
  for (const auto& row : h.rows) {
    // The text of "{:.9g}" (csv_number.h), one value's room at a time.
    std::size_t used = out.size();
    out.resize(used + row.size() * (csv::kG9MaxChars + 1) + 1);
    char* at = out.data() + used;
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i > 0) *at++ = ',';
      at = csv::write_g9(row[i], at);
    }
    *at++ = '\n';
    out.resize(static_cast<std::size_t>(at - out.data()));
  }
  return out;
}

// Road profile along the travelled stretch and its periodogram against the target PSD.
void write_road_files(const fs::path& dir, const CaseOutcome& c, json& road) {
  const auto& spec = *c.spec;
  auto profile = c.prepared->road(c.realisations.front().seed);
  if (!profile) return;
  const auto& deck = spec.bridge->deck;
  double x0 = deck.x_start, x1 = deck.x_end;
  for (const auto& v : c.prepared->vehicles()) {
    x0 = std::min(x0, v.tyre_x(0, 0.0) - 10.0);
    x1 = std::max(x1, v.tyre_x(0, c.prepared->end_time_s()));
  }
  const double dx = 0.05;
  const long n = static_cast<long>((x1 - x0) / dx) + 1;
  std::vector<double> left(static_cast<std::size_t>(n));
  fmt::memory_buffer csv;
  fmt::format_to(std::back_inserter(csv), "station_m,left_m,right_m\n");
  for (long i = 0; i < n; ++i) {
    double x = x0 + dx * static_cast<double>(i);
    left[static_cast<std::size_t>(i)] = profile->height(x, 0);
    fmt::format_to(std::back_inserter(csv), "{:.4f},{:.6e},{:.6e}\n", x,
                   left[static_cast<std::size_t>(i)], profile->height(x, 1));
  }
  write_file_atomic(dir / "road" / (spec.name + ".csv"), fmt::to_string(csv));
  road["profile_csv"] = "road/" + spec.name + ".csv";

  if (!spec.road.roughness) return;
  // One-sided periodogram G(n_k) = 2 dx |X_k|^2 / N, band-averaged on a log scale.
  const std::vector<std::complex<double>> X = detail::dft(left);
  const auto& rs = *spec.road.roughness;
  const double length = dx * static_cast<double>(n);
  std::string psd = "n_per_m,periodogram_m3,target_m3\n";
  const int bins = 40;
  const double lo = std::log(std::max(rs.n1, 1.0 / length)), hi = std::log(rs.n2);
  for (int b = 0; b < bins; ++b) {
    double a = std::exp(lo + (hi - lo) * b / bins), e = std::exp(lo + (hi - lo) * (b + 1) / bins);
    double sum = 0;
    int count = 0;
    for (long k = 1; k < n / 2; ++k) {
      double nk = static_cast<double>(k) / length;
      if (nk < a || nk >= e) continue;
      sum += 2.0 * dx * std::norm(X[static_cast<std::size_t>(k)]) / static_cast<double>(n);
      ++count;
    }
    if (count == 0) continue;
    double centre = std::sqrt(a * e);
    double target = rs.gd_n0 * std::pow(centre / 0.1, -rs.waviness);
    psd += fmt::format("{:.6e},{:.6e},{:.6e}\n", centre, sum / count, target);
  }
  write_file_atomic(dir / "road" / (spec.name + "-psd.csv"), psd);
  road["psd_csv"] = "road/" + spec.name + "-psd.csv";
}

// Where the vehicle's first tyre is along global X, every 0.25 s: lets the report put
// span boundaries and the truck's position on its time axes.
template <class Vehicle>
json vehicle_track(const Vehicle& v, double end_s) {
  std::vector<double> t, x;
  for (int i = 0; i * 0.25 < end_s + 0.25; ++i) {
    const double ti = std::min(i * 0.25, end_s);
    t.push_back(ti);
    x.push_back(v.tyre_x(0, ti));
  }
  return {{"t_s", t}, {"x_m", x}};
}

// The vertical shapes of the first modes along the first vehicle's lane, for the report's
// mode-shape gallery and the MAC pairing of modes between cases (docs/results-format.md).
void write_deck_modes(const fs::path& dir, const CaseOutcome& c, json& j) {
  const auto& spec = *c.spec;
  const auto& modes = c.prepared->modes();
  const auto& deck = spec.bridge->deck;
  // The analysis keeps the deck rows of the first modes for this (run_case.h, kDeckModes).
  const long count =
      std::min<long>(kDeckModes, std::max<long>(modes.shapes_full.cols(), modes.rows.modes()));
  if (count == 0 || !(deck.x_end > deck.x_start)) return;
  const double y = spec.vehicles.empty() ? 0.0 : spec.vehicles.front().lane_y;
  fmt::memory_buffer csv;
  fmt::format_to(std::back_inserter(csv), "x_m");
  for (long k = 0; k < count; ++k) fmt::format_to(std::back_inserter(csv), ",mode_{}", k + 1);
  csv.push_back('\n');
  const int stations = 201;
  const fem::DeckSampler sampler(spec.bridge->model, deck);  // DeckLine's weights, bit for bit
  for (int i = 0; i < stations; ++i) {
    const double x = deck.x_start + (deck.x_end - deck.x_start) * i / (stations - 1);
    const auto w = sampler.weights(x, y);
    if (!w.on_deck) continue;
    fmt::format_to(std::back_inserter(csv), FMT_COMPILE("{:.4f}"), x);
    // The text of ",{:.6e}" per mode (csv_number.h).
    const std::size_t used = csv.size();
    csv.resize(used + static_cast<std::size_t>(count) * (csv::kG9MaxChars + 1) + 1);
    char* at = csv.data() + used;
    for (long k = 0; k < count; ++k) {
      *at++ = ',';
      at = csv::write_e6(fem::mode_at(modes, w.vertical, static_cast<int>(k)), at);
    }
    *at++ = '\n';
    csv.resize(static_cast<std::size_t>(at - csv.data()));
  }
  write_file_atomic(dir / "deck-modes" / (spec.name + ".csv"),
                    std::string_view(csv.data(), csv.size()));
  j["modal"]["deck_shapes_csv"] = "deck-modes/" + spec.name + ".csv";
  j["modal"]["deck_shapes_y_m"] = y;
}

json case_json(const CaseOutcome& c, const StudySpec& study) {
  const auto& spec = *c.spec;
  const auto& prep = *c.prepared;
  const auto& primary = c.realisations.front();
  json j;
  j["name"] = spec.name;
  j["label"] = spec.label;
  j["description"] = spec.description;
  j["scene_file"] = spec.scene_file.string();
  if (spec.sweep) {
    json values = json::object();
    for (const auto& [key, value] : spec.sweep->values) values[key] = value;
    j["sweep"] = {{"base_case", spec.sweep->base_case},
                  {"point", spec.sweep->point},
                  {"values", values},
                  {"speed_km_h", spec.sweep->speed_km_h}};
  }
  const auto& modes = prep.modes();
  std::vector<double> f(modes.frequency_hz.data(),
                        modes.frequency_hz.data() + modes.frequency_hz.size());
  j["modal"] = {{"frequencies_hz", f},
                {"dominant_direction", modes.dominant_direction},
                {"modes_used", prep.modes_used()}};
  json probes = json::object();
  for (const auto& [name, m] : primary.probes) {
    probes[name] = {{"deflection_min_m", m.deflection_min_m},
                    {"deflection_max_m", m.deflection_max_m},
                    {"velocity_absmax_m_s", m.velocity_absmax_m_s},
                    {"acceleration_absmax_m_s2", m.acceleration_absmax_m_s2},
                    {"deflection_static_min_m", number_or_null(m.deflection_static_min_m)},
                    {"daf", number_or_null(m.daf)}};
  }
  for (const auto& p : spec.bridge->probes)
    if (probes.contains(p.name)) probes[p.name]["x_m"] = p.x;
  j["probes"] = probes;
  json vehicles = json::array();
  for (std::size_t k = 0; k < primary.vehicles.size(); ++k) {
    const auto& v = primary.vehicles[k];
    const auto& vs = spec.vehicles[k];
    const auto& vi = prep.vehicles()[k];
    double mass = 0;
    for (const auto& b : vs.model.bodies) mass += b.mass;
    json events = json::array();
    for (const auto& e : v.events)
      events.push_back(
          {{"t_s", e.t_start}, {"tyre", e.tyre}, {"duration_s", number_or_null(e.duration)}});
    vehicles.push_back(
        {{"name", v.name},
         {"preset", vs.preset},
         {"mass_kg", mass},
         {"dof_count", vi.assembled.size()},
         {"speed_m_s", vs.speed_m_s},
         {"lane", vs.lane},
         {"body_vertical_acceleration_absmax_m_s2", v.body_vertical_acceleration_absmax_m_s2},
         {"contact_losses", v.contact_losses},
         {"contact_loss_events", events},
         {"track", vehicle_track(vi, prep.end_time_s())}});
  }
  j["vehicles"] = vehicles;
  if (c.realisations.size() > 1) {
    json r;
    r["count"] = c.realisations.size();
    std::vector<unsigned> seeds;
    for (const auto& x : c.realisations) seeds.push_back(x.seed);
    r["seeds"] = seeds;
    for (const auto& [name, m] : primary.probes) {
      std::vector<double> dmin, vmax, amax, daf;
      bool daf_known = true;
      for (const auto& x : c.realisations) {
        const auto& pm = x.probes.at(name);
        dmin.push_back(pm.deflection_min_m);
        vmax.push_back(pm.velocity_absmax_m_s);
        amax.push_back(pm.acceleration_absmax_m_s2);
        daf.push_back(pm.daf);
        daf_known = daf_known && std::isfinite(pm.daf);
      }
      auto entry = [](const std::vector<double>& v) {
        const comparison::SampleStats s = comparison::sample_stats(v);
        return json{{"mean", s.mean}, {"std", s.std}, {"values", v}};
      };
      r[name] = {{"deflection_min_m", entry(dmin)},
                 {"velocity_absmax_m_s", entry(vmax)},
                 {"acceleration_absmax_m_s2", entry(amax)}};
      // Beyond the contract: the DAF seed by seed, for the DAF-against-speed curves.
      if (daf_known) r[name]["daf"] = entry(daf);
    }
    j["realisations"] = r;
  }
  const auto& bridge = *spec.bridge;
  json sections = json::array();
  std::vector<std::string> section_groups(bridge.model.sections.size());
  for (const auto& b : bridge.model.beams)
    if (b.section >= 0) section_groups[b.section] = b.group;
  for (const auto& t : bridge.model.trusses)
    if (t.section >= 0) section_groups[t.section] = t.group;
  for (std::size_t i = 0; i < bridge.model.sections.size(); ++i) {
    const auto& s = bridge.model.sections[i];
    sections.push_back({{"name", s.name},
                        {"group", section_groups[i]},
                        {"EA_N", s.EA},
                        {"EIy_N_m2", s.EIy},
                        {"EIz_N_m2", s.EIz},
                        {"GJ_N_m2", s.GJ},
                        {"mass_per_length_kg_m", s.mass_per_length}});
  }
  json figures = json::array();
  for (const auto& fgr : bridge.figures)
    figures.push_back({{"name", fgr.name}, {"value", fgr.value}, {"unit", fgr.unit}});
  j["model"] = {{"kind", bridge.kind},
                {"nodes", bridge.model.nodes.size()},
                {"elements", bridge.model.beams.size() + bridge.model.trusses.size() +
                                 bridge.model.springs.size()},
                {"dofs", prep.system().reduced_size()},
                {"total_mass_kg", fem::total_mass(bridge.model)},
                {"deck_x_m", {bridge.deck.x_start, bridge.deck.x_end}},
                {"figures", figures},
                {"sections", sections},
                {"assumptions", bridge.assumptions}};
  json road = json::object();
  if (spec.road.roughness) {
    const auto& rs = *spec.road.roughness;
    road = {{"class", spec.road.class_name},
            {"level", spec.road.level},
            {"gd_n0_m3", rs.gd_n0},
            {"n1_per_m", rs.n1},
            {"n2_per_m", rs.n2},
            {"harmonics", rs.harmonics},
            {"seed", primary.seed},
            {"convention", rs.convention == road::AmplitudeConvention::kIso ? "iso" : "paper"},
            {"track_coherence", rs.track_coherence},
            {"waviness", rs.waviness}};
    // The ISO 8608 class limits, so that the report need not know the class table.
    if (spec.road.class_name.size() == 1) {
      const char cls = spec.road.class_name[0];
      road["class_gd_n0_m3"] = {road::iso8608_gd_n0(cls, road::Level::kLower),
                                road::iso8608_gd_n0(cls, road::Level::kGeometricMean),
                                road::iso8608_gd_n0(cls, road::Level::kUpper)};
    }
  } else {
    road = {{"class", "smooth"}};
  }
  j["road"] = road;
  const auto& a = spec.analysis;
  j["integration"] = {
      {"representation", a.representation == Representation::kModal ? "modal" : "full"},
      {"dt_s", primary.dt_s},
      {"steps", primary.steps},
      {"beta", a.newmark.beta},
      {"gamma", a.newmark.gamma},
      {"modes", prep.modes_used()},
      {"unsettled_contact_steps", primary.unsettled_contact_steps}};
  (void)study;
  return j;
}

// Wall time per phase for --verbose and summary.json "timing_s" (beyond the contract).
struct PhaseTimes {
  double modal = 0, integration = 0, output = 0;  ///< s
};

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string format_times(const PhaseTimes& t) {
  return fmt::format("modal {:.2f} s, integration {:.2f} s, output {:.2f} s", t.modal,
                     t.integration, t.output);
}

// In a catch block of task i: keeps its exception and lowers first_failed to i when no
// earlier task has failed, so that the tasks after it are skipped.
void keep_failure(std::vector<std::exception_ptr>& errors, std::atomic<std::size_t>& first_failed,
                  std::size_t i) {
  errors[i] = std::current_exception();
  std::size_t seen = first_failed.load();
  while (i < seen && !first_failed.compare_exchange_weak(seen, i)) {
  }
}

// Runs body(i) for every i in [0, n) on the arena's workers. Each task writes only its own
// slots, so the results do not depend on the order tasks finish in. A failure is rethrown
// after the others have stopped: the one with the lowest index, so that which error is
// reported does not depend on the thread count either (tasks above a failed index are
// skipped; those below it still run, as they would have in order).
// A single task runs on the calling thread: the arena is made lazily, so a run of one case
// and one realisation starts no worker threads at all (their start-up, stacks and the
// scalable allocator's first use were a tenth of the small case's process time, issue 11).
template <class Body>
void for_each_task(tbb::task_arena& arena, std::size_t n, Body&& body) {
  if (n == 1) {
    body(std::size_t{0});
    return;
  }
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> first_failed{n};
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            if (i > first_failed.load()) continue;
            try {
              body(i);
            } catch (...) {
              keep_failure(errors, first_failed, i);
            }
          }
        },
        tbb::simple_partitioner());
  });
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// Runs body(order[0]), body(order[1]), ... on the arena's workers, each worker taking the
// next one in `order` when it is free (a greedy list schedule: with the longest tasks first it
// leaves at most one short task running alone at the end). Errors as for_each_task: the
// first one in `order` is rethrown, and tasks after a failed one are skipped.
template <class Body>
void for_each_in_order(tbb::task_arena& arena, const std::vector<std::size_t>& order, Body&& body) {
  const std::size_t n = order.size();
  if (n == 1) {
    body(order.front());
    return;
  }
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> first_failed{n};
  const auto runners = static_cast<std::size_t>(std::max(1, arena.max_concurrency()));
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, std::min(runners, n), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t r = range.begin(); r != range.end(); ++r)
            for (std::size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
              if (i > first_failed.load()) continue;
              try {
                body(order[i]);
              } catch (...) {
                keep_failure(errors, first_failed, i);
              }
            }
        },
        tbb::simple_partitioner());
  });
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// The case's files and its summary.json entry (everything but the study-wide parts).
json case_output(const fs::path& out, const CaseOutcome& c, const CaseOutcome* base,
                 const StudySpec& study) {
  json j = case_json(c, study);
  if (study.is_study && base != nullptr && &c != base) {
    json red = json::object(), red_paired = json::object();
    for (const auto& [name, m] : c.realisations.front().probes) {
      auto it = base->realisations.front().probes.find(name);
      if (it == base->realisations.front().probes.end()) continue;
      const auto& b = it->second;
      red[name] = {
          {"deflection", comparison::reduction(m.deflection_min_m, b.deflection_min_m)},
          {"velocity", comparison::reduction(m.velocity_absmax_m_s, b.velocity_absmax_m_s)},
          {"acceleration",
           comparison::reduction(m.acceleration_absmax_m_s2, b.acceleration_absmax_m_s2)}};
      json paired = comparison::paired_reductions(c, *base, name);
      if (!paired.is_null()) red_paired[name] = paired;
    }
    j["reduction_vs_baseline_percent"] = red;
    // Beyond the contract: the same reductions seed by seed, so that a difference can be
    // told from the scatter between road realisations.
    if (!red_paired.empty()) j["reduction_vs_baseline_realisations_percent"] = red_paired;
  }
  json spectrum = json::object();
  for (const auto& [name, m] : c.realisations.front().probes) {
    json b = comparison::bands_json(
        comparison::acceleration_bands(c.realisations.front().history, name));
    if (!b.is_null()) spectrum[name] = b;
  }
  if (!spectrum.empty()) j["acceleration_spectrum"] = spectrum;
  if (json cf = comfort::comfort_json(c.realisations.front().history); !cf.is_null())
    j["comfort"] = cf;
  write_deck_modes(out, c, j);
  write_envelope(out, c.spec->name, c.realisations.front().envelope, j);
  json road = j["road"];
  write_road_files(out, c, road);
  j["road"] = road;
  const fmt::memory_buffer history = write_history_csv(c.realisations.front().history);
  write_file_atomic(out / "histories" / (c.spec->name + ".csv"),
                    std::string_view(history.data(), history.size()));
  return j;
}

}  // namespace

CaseSpec effective_case(const CaseSpec& c, const StudyOptions& options) {
  CaseSpec s = c;
  if (options.realisations_override > 0) s.monte_carlo.realisations = options.realisations_override;
  if (options.representation_override == "modal")
    s.analysis.representation = Representation::kModal;
  if (options.representation_override == "full") s.analysis.representation = Representation::kFull;
  return s;
}

std::vector<StudyTask> study_tasks(const StudySpec& study, const StudyOptions& options) {
  std::vector<int> counts;
  int most = 0;
  for (const auto& c : study.cases) {
    counts.push_back(std::max(1, effective_case(c, options).monte_carlo.realisations));
    most = std::max(most, counts.back());
  }
  // Realisation-major order: the primaries (histories, frames, the largest tasks) first.
  std::vector<StudyTask> tasks;
  for (int k = 0; k < most; ++k)
    for (std::size_t i = 0; i < counts.size(); ++i)
      if (k < counts[i]) tasks.push_back({i, k});
  return tasks;
}

RealisationResult run_study_task(const PreparedCase& prepared, int realisation,
                                 const StudyOptions& options,
                                 const std::function<void(long)>& on_step) {
  const auto& s = prepared.spec();
  const unsigned seed0 = s.monte_carlo.first_seed.value_or(prepared.base_seed());
  RunOptions ro;
  ro.record_history = realisation == 0;
  ro.frame_rate = (realisation == 0 && options.render && s.render.enabled) ? s.render.fps : 0.0;
  ro.on_step = on_step;
  return run_realisation(prepared, seed0 + static_cast<unsigned>(realisation), ro);
}

std::vector<std::vector<std::size_t>> lockstep_groups(const std::vector<StudyTask>& tasks) {
  std::vector<std::vector<std::size_t>> groups;
  std::map<std::pair<std::size_t, int>, std::size_t> group_of;  // (case, block) -> group
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const auto key = std::make_pair(tasks[t].case_index, tasks[t].realisation / kLockstepMembers);
    auto [it, added] = group_of.try_emplace(key, groups.size());
    if (added) groups.emplace_back();
    groups[it->second].push_back(t);
  }
  return groups;
}

std::vector<std::size_t> longest_first(const std::vector<double>& work) {
  std::vector<std::size_t> order(work.size());
  for (std::size_t g = 0; g < order.size(); ++g) order[g] = g;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return work[a] > work[b]; });
  return order;
}

std::vector<RealisationResult> run_study_group(
    const PreparedCase& prepared, const std::vector<int>& realisations, const StudyOptions& options,
    const std::vector<std::function<void(long)>>& on_step) {
  const auto& s = prepared.spec();
  const unsigned seed0 = s.monte_carlo.first_seed.value_or(prepared.base_seed());
  std::vector<unsigned> seeds;
  std::vector<RunOptions> runs;
  for (std::size_t k = 0; k < realisations.size(); ++k) {
    const int realisation = realisations[k];
    // As run_study_task, realisation by realisation.
    RunOptions ro;
    ro.record_history = realisation == 0;
    ro.frame_rate = (realisation == 0 && options.render && s.render.enabled) ? s.render.fps : 0.0;
    if (k < on_step.size()) ro.on_step = on_step[k];
    seeds.push_back(seed0 + static_cast<unsigned>(realisation));
    runs.push_back(std::move(ro));
  }
  return run_realisations(prepared, seeds, runs);
}

StudyResult run_study(const StudySpec& study, const fs::path& out, const StudyOptions& options) {
  StudyResult result;
  auto& outcomes = result.outcomes;
  fs::create_directories(out);
  const int jobs = resolve_jobs(options.jobs);
  // vbi's threads are the cases and realisations; BLAS stays on one thread inside them (and
  // so the answers do not depend on --jobs; see vbi/core/threads.h).
  use_single_threaded_blas();
  tbb::task_arena arena(jobs);
  log::verbose("{} worker thread{}", jobs, jobs == 1 ? "" : "s");

  const std::size_t n_cases = study.cases.size();
  outcomes.resize(n_cases);
  std::vector<PhaseTimes> times(n_cases);
  PhaseTimes wall;
  for (std::size_t i = 0; i < n_cases; ++i)
    outcomes[i].spec = std::make_shared<CaseSpec>(effective_case(study.cases[i], options));

  // Modal analysis of every case, cases in parallel; done first so that the progress line
  // can count steps.
  const auto t_modal = Clock::now();
  {
    // Cases that differ only in what a sweep varies (speed, seed, lane, vehicle) share one
    // bridge analysis: each distinct one is analysed once, then every case is prepared on it.
    std::vector<std::size_t> leader(n_cases);
    std::vector<std::size_t> leaders;
    for (std::size_t i = 0; i < n_cases; ++i) {
      leader[i] = i;
      for (std::size_t j : leaders)
        if (same_bridge_analysis(*outcomes[j].spec, *outcomes[i].spec)) {
          leader[i] = j;
          break;
        }
      if (leader[i] == i) leaders.push_back(i);
    }
    std::vector<std::shared_ptr<const BridgeAnalysis>> analyses(n_cases);
    Progress progress("analysing", static_cast<double>(leaders.size() + n_cases));
    std::atomic<long> prepared{0};
    // Assembled first, with a Sturm count of the modes each will solve for (none when
    // cached), so that the solves run longest first: a greedy schedule then ends on a short
    // one. In the given order the study's two largest came last, and one core idled for
    // the last bridge's second half (4.5 s of the 42 s modal phase).
    std::vector<fem::AssembledModel> systems(leaders.size());
    std::vector<double> solve_work(leaders.size(), 0.0);
    std::optional<fem::ModeCache> cache;
    if (!options.mode_cache.empty()) cache.emplace(options.mode_cache);
    for_each_task(arena, leaders.size(), [&](std::size_t k) {
      const CaseSpec& spec = *outcomes[leaders[k]].spec;
      log::verbose("{}: assembling the bridge", spec.name);
      const auto t_case = Clock::now();
      systems[k] = assemble_bridge(spec);
      solve_work[k] =
          fem::modes_to_solve(systems[k], {spec.analysis.modes, spec.analysis.max_frequency_hz},
                              cache ? &*cache : nullptr);
      times[leaders[k]].modal = seconds_since(t_case);
    });
    for_each_in_order(arena, longest_first(solve_work), [&](std::size_t k) {
      const std::size_t i = leaders[k];
      log::verbose("{}: analysing the bridge ({} modes to solve)", outcomes[i].spec->name,
                   static_cast<long>(solve_work[k]));
      const auto t_case = Clock::now();
      // Numbers only: the rows of the deck lines under every sharing case's tyres and
      // probes are all the runs read (issue 11).
      ShapeScope scope;
      if (!options.render) {
        scope.every_dof = false;
        for (std::size_t j = 0; j < n_cases; ++j)
          if (leader[j] == i) {
            const std::vector<double> y = deck_positions(*outcomes[j].spec);
            scope.deck_y.insert(scope.deck_y.end(), y.begin(), y.end());
          }
      }
      analyses[i] =
          analyse_bridge(*outcomes[i].spec, std::move(systems[k]), options.mode_cache, scope);
      times[i].modal += seconds_since(t_case);
      progress.update(static_cast<double>(++prepared));
    });
    for_each_task(arena, n_cases, [&](std::size_t i) {
      auto& c = outcomes[i];
      const auto t_case = Clock::now();
      c.prepared = std::make_unique<PreparedCase>(*c.spec, analyses[leader[i]]);
      times[i].modal += seconds_since(t_case);
      progress.update(static_cast<double>(++prepared));
    });
  }
  wall.modal = seconds_since(t_modal);
  // One road table per distinct seed and stretch for the whole study (the cases repeat the
  // same seeds): shared read-only, the same numbers as each case's own.
  {
    auto road_tables = std::make_shared<road::FftProfileCache>();
    for (auto& c : outcomes) {
      const CaseSpec& s = *c.spec;
      const unsigned seed0 = s.monte_carlo.first_seed.value_or(c.prepared->base_seed());
      std::vector<unsigned> seeds;
      for (int k = 0; k < std::max(1, s.monte_carlo.realisations); ++k)
        seeds.push_back(seed0 + static_cast<unsigned>(k));
      c.prepared->share_road_tables(road_tables, seeds);
    }
  }

  long total_steps = 0;
  for (std::size_t i = 0; i < n_cases; ++i) {
    const auto& c = outcomes[i];
    const auto& s = *c.spec;
    log::verbose("{}: {} DOFs, {} modes retained (up to {:.2f} Hz), dt = {:.4g} s, {} steps",
                 s.name, c.prepared->system().reduced_size(), c.prepared->modes_used(),
                 c.prepared->modes().frequency_hz[c.prepared->modes_used() - 1], c.prepared->dt_s(),
                 c.prepared->steps());
    const int n = std::max(1, s.monte_carlo.realisations);
    total_steps += c.prepared->steps() * n;
    outcomes[i].realisations.resize(static_cast<std::size_t>(n));
  }
  // Realisations of one case may run at once: run_realisation reads the PreparedCase only.
  const std::vector<StudyTask> tasks = study_tasks(study, options);
  const bool sharded = options.shard_count > 0;
  // This run's tasks: all of them, or every N-th for shard K/N (--shard).
  std::vector<std::size_t> mine;
  for (std::size_t t = 0; t < tasks.size(); ++t)
    if (!sharded || t % static_cast<std::size_t>(options.shard_count) ==
                        static_cast<std::size_t>(options.shard_index - 1))
      mine.push_back(t);

  std::vector<double> task_seconds(tasks.size());
  std::vector<RealisationResult> results(tasks.size());
  const auto t_integration = Clock::now();
  {
    Progress progress("solving", static_cast<double>(total_steps));
    std::atomic<long> done{0};
    auto run_task = [&](std::size_t t) {
      const auto& task = tasks[t];
      const auto& c = outcomes[task.case_index];
      long reported = 0;  // steps of this task already added to `done`
      auto on_step = [&](long step) {
        if (step % 256 != 0 || step <= reported) return;
        const long add = step - reported;
        reported = step;
        progress.update(static_cast<double>(done.fetch_add(add) + add));
      };
      const auto t_run = Clock::now();
      RealisationResult r = run_study_task(*c.prepared, task.realisation, options, on_step);
      task_seconds[t] = seconds_since(t_run);
      done.fetch_add(c.prepared->steps() - reported);
      return r;
    };
    if (options.executor && !sharded) {
      options.executor(tasks, run_task, results);
    } else if (sharded) {
      for_each_task(arena, mine.size(),
                    [&](std::size_t m) { results[mine[m]] = run_task(mine[m]); });
    } else {
      // Lockstep groups (run_realisations): up to kLockstepMembers consecutive realisations
      // of one case, in the order of their first task (the primaries' groups first). The
      // grouping is fixed, not taken from --jobs, and each realisation's results are those of
      // a run of its own, so the output does not depend on the thread count.
      const std::vector<std::vector<std::size_t>> groups = lockstep_groups(tasks);
      // Started longest first: a group's time goes as retained modes x steps per member, and
      // the first realisation (deck envelope, histories) costs about half a member more (the
      // envelope kernel and history rows were 10 % of the built-in study's integration CPU
      // with 7 primaries among 70 realisations, perf, issue 11). Without it the two-core
      // built-in study left one of its largest groups running alone for about 2 s.
      std::vector<double> work;
      for (const auto& members : groups) {
        const auto& p = *outcomes[tasks[members.front()].case_index].prepared;
        double per_member =
            static_cast<double>(std::max(1, p.modes_used())) * static_cast<double>(p.steps());
        double n = static_cast<double>(members.size());
        for (const std::size_t t : members)
          if (tasks[t].realisation == 0) n += 0.5;
        work.push_back(per_member * n);
      }
      for_each_in_order(arena, longest_first(work), [&](std::size_t g) {
        const std::vector<std::size_t>& members = groups[g];
        const auto& c = outcomes[tasks[members.front()].case_index];
        std::vector<long> reported(members.size(), 0);
        std::vector<std::function<void(long)>> on_step;
        for (std::size_t k = 0; k < members.size(); ++k)
          on_step.emplace_back([&, k](long step) {
            if (step % 256 != 0 || step <= reported[k]) return;
            const long add = step - reported[k];
            reported[k] = step;
            progress.update(static_cast<double>(done.fetch_add(add) + add));
          });
        std::vector<int> realisations;
        for (const std::size_t t : members) realisations.push_back(tasks[t].realisation);
        const auto t_run = Clock::now();
        std::vector<RealisationResult> r =
            run_study_group(*c.prepared, realisations, options, on_step);
        const double seconds = seconds_since(t_run);
        for (std::size_t k = 0; k < members.size(); ++k) {
          task_seconds[members[k]] = seconds / static_cast<double>(members.size());
          done.fetch_add(c.prepared->steps() - reported[k]);
          results[members[k]] = std::move(r[k]);
        }
      });
    }
  }
  wall.integration = seconds_since(t_integration);
  if (sharded) {
    std::vector<std::pair<std::size_t, const RealisationResult*>> done;
    for (std::size_t t : mine) done.emplace_back(t, &results[t]);
    write_shard(out, study, options, tasks.size(), done);
    return result;
  }
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    times[tasks[t].case_index].integration += task_seconds[t];
    outcomes[tasks[t].case_index].realisations[static_cast<std::size_t>(tasks[t].realisation)] =
        std::move(results[t]);
  }
  for (const auto& c : outcomes)
    for (const auto& r : c.realisations)
      if (r.unsettled_contact_steps > 0)
        log::warn("{}: the contact state did not settle in {} steps", c.spec->name,
                  r.unsettled_contact_steps);

  const auto t_output = Clock::now();
  json& summary = result.summary;
  summary["vbi_version"] = kVersion;
  summary["scene"] =
      options.scene_display.empty() ? study.scene_file.string() : options.scene_display;
  summary["title"] = study.title;
  if (study.is_study) summary["baseline"] = study.baseline;
  // The probe the study is judged at: the main-span centre when the bridge has one, else
  // the first probe the scene names.
  if (!outcomes.empty() && !outcomes.front().spec->bridge->probes.empty()) {
    const auto& probes = outcomes.front().spec->bridge->probes;
    summary["main_probe"] = probes.front().name;
    for (const auto& p : probes)
      if (p.name == "main-span-centre") summary["main_probe"] = p.name;
  }
  const CaseOutcome* base = nullptr;
  for (const auto& c : outcomes)
    if (c.spec->name == study.baseline) base = &c;
  // A sweep compares each point with the baseline case at the same point.
  auto base_of = [&](const CaseOutcome& c) -> const CaseOutcome* {
    if (!c.spec->sweep || !base || !base->spec->sweep) return base;
    for (const auto& b : outcomes)
      if (b.spec->sweep && b.spec->sweep->base_case == base->spec->sweep->base_case &&
          b.spec->sweep->point == c.spec->sweep->point)
        return &b;
    return nullptr;
  };
  // Every case's files in parallel; its summary entry goes into its own slot.
  std::vector<json> case_entries(n_cases);
  for_each_task(arena, n_cases, [&](std::size_t i) {
    const auto t_case = Clock::now();
    case_entries[i] = case_output(out, outcomes[i], base_of(outcomes[i]), study);
    times[i].output = seconds_since(t_case);
  });
  json cases_json = json::array();
  PhaseTimes total;
  for (std::size_t i = 0; i < n_cases; ++i) {
    json& j = case_entries[i];
    j["timing_s"] = {{"modal", times[i].modal},
                     {"integration", times[i].integration},
                     {"output", times[i].output}};
    log::verbose("{}: {}", outcomes[i].spec->name, format_times(times[i]));
    // A case's scene file is shown the way the study's is (the built-in default's folder
    // as "scenes/...", not this machine's install path) when it lies beside the study.
    if (!options.scene_display.empty()) {
      const fs::path rel = fs::path(j["scene_file"].get<std::string>())
                               .lexically_relative(study.scene_file.parent_path());
      if (!rel.empty() && *rel.begin() != "..")
        j["scene_file"] = (fs::path(options.scene_display).parent_path() / rel).generic_string();
    }
    total.modal += times[i].modal;
    total.integration += times[i].integration;
    total.output += times[i].output;
    cases_json.push_back(std::move(j));
  }
  if (json sw = sweep_summary(study, cases_json); !sw.is_null()) summary["sweep"] = sw;
  summary["cases"] = std::move(cases_json);
  if (!study.schemes.empty()) {
    json schemes = json::array();
    for (const auto& s : study.schemes)
      schemes.push_back({{"name", s.name}, {"label", s.label}, {"cases", s.cases}});
    summary["schemes"] = schemes;
  }
  if (!study.paper_values.empty()) {
    json pc = json::object();
    for (const auto& [name, v] : study.paper_values)
      pc[name] = {{"deflection_min_m", v.deflection_min_m},
                  {"velocity_absmax_m_s", v.velocity_absmax_m_s},
                  {"acceleration_absmax_m_s2", v.acceleration_absmax_m_s2}};
    summary["paper_reference"] = {
        {"source", study.paper_source},
        {"cases", pc},
        {"explanations", comparison::paper_explanations(study, outcomes)}};
  }
  if (!study.assumptions.empty()) summary["assumptions"] = study.assumptions;
  if (auto w = comparison::truck_weight_scaling(study, outcomes))
    summary["truck_weight_scaling"] = *w;
  write_file_atomic(out / "summary.json", summary.dump(2) + "\n");
  wall.output = seconds_since(t_output);  // the per-case files and summary.json
  log::verbose("timing, all cases (sum over cases): {}", format_times(total));
  log::verbose("phase wall time ({} thread{}): {}", jobs, jobs == 1 ? "" : "s", format_times(wall));
  print_summary_table(summary);

  // Frames, animations (vbi::media) and the report (vbi::report) are the command's stages
  // after this one: simulation knows neither pictures nor HTML.
  return result;
}

void run_modal(const StudySpec& study, const fs::path& out, int vtk_modes,
               const fs::path& mode_cache) {
  json modes_json;
  json cases = json::array();
  std::optional<fem::ModeCache> cache;
  if (!mode_cache.empty()) cache.emplace(mode_cache);
  for (const auto& s : study.cases) {
    auto system = fem::assemble(s.bridge->model);
    const auto modes = fem::selected_modes(s.bridge->model, system,
                                           {s.analysis.modes, s.analysis.max_frequency_hz},
                                           cache ? &*cache : nullptr);
    fmt::print("{} ({} DOFs)\n{:>5} {:>12} {:>14} {:>12} {:>12} {:>12}\n", s.name,
               system.reduced_size(), "mode", "f [Hz]", "direction", "m_eff,X [%]", "m_eff,Y [%]",
               "m_eff,Z [%]");
    for (Eigen::Index i = 0; i < modes.omega.size(); ++i) {
      auto pct = [&](int d) {
        return modes.total_mass[d] > 0 ? 100.0 * modes.effective_mass(i, d) / modes.total_mass[d]
                                       : 0.0;
      };
      fmt::print("{:>5} {:>12.4f} {:>14} {:>12.2f} {:>12.2f} {:>12.2f}\n", i + 1,
                 modes.frequency_hz[i], modes.dominant_direction[static_cast<std::size_t>(i)],
                 pct(0), pct(1), pct(2));
    }
    std::vector<double> f(modes.frequency_hz.data(),
                          modes.frequency_hz.data() + modes.frequency_hz.size());
    json em = json::array();
    for (Eigen::Index i = 0; i < modes.omega.size(); ++i)
      em.push_back(
          {modes.effective_mass(i, 0), modes.effective_mass(i, 1), modes.effective_mass(i, 2)});
    cases.push_back({{"name", s.name},
                     {"frequencies_hz", f},
                     {"dominant_direction", modes.dominant_direction},
                     {"effective_mass_kg_xyz", em},
                     {"dofs", system.reduced_size()}});
    const fem::ModalResult shown = fem::leading_modes(modes, vtk_modes);
    fem::write_mode_shapes_vtk(out / "modes", s.name, s.bridge->model, shown);
  }
  modes_json["vbi_version"] = kVersion;
  modes_json["cases"] = cases;
  write_file_atomic(out / "modes.json", modes_json.dump(2) + "\n");
}

}  // namespace vbi::simulation
