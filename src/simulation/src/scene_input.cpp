#include "vbi/simulation/scene_input.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <set>

#include "vbi/bridges/simple_beam.h"
#include "vbi/core/data_paths.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/core/output_paths.h"
#include "vbi/fem/model.h"
#include "vbi/simulation/bridge_input.h"
#include "vbi/simulation/motion_input.h"
#include "vbi/simulation/road_input.h"
#include "vbi/simulation/sweep.h"
#include "vbi/simulation/vehicle_input.h"
#include "vbi/simulation/work_estimate.h"

namespace vbi::simulation {

namespace fs = std::filesystem;
using scene::Range;
using scene::Table;

namespace {

// Fewest time steps a crossing may be cut into with an explicit dt_s.
constexpr int kMinCrossingSteps = 10;

// A name as it can be shown in a one-line message: control bytes as \xNN.
std::string printable(const std::string& s) {
  std::string out;
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    out += (c < 0x20 || c == 0x7f) ? fmt::format("\\x{:02x}", c) : std::string(1, ch);
  }
  return out;
}

// ---------------------------------------------------------------------------
// Bridges: a registry from `type` to its reader, so new generators plug in here.

using BridgeReader = std::function<bridges::GeneratedBridge(const Table&)>;

bridges::GeneratedBridge read_simple_beam(const Table& t) {
  bridges::SimpleBeamParameters p;
  p.length = t.number("length_m", Range::positive("m"));
  p.E = t.number("E_Pa", Range::positive("Pa"));
  p.I = t.number("I_m4", Range::positive("m^4"));
  p.mass_per_length = t.number("mass_per_length_kg_m", Range::positive("kg/m"));
  p.poisson = t.number("poisson", {-1.0, 0.5, true, true, ""}, 0.2);
  p.area = t.number("area_m2", Range::positive("m^2"), p.area);
  p.lateral_stiffness_factor =
      t.number("lateral_stiffness_factor", Range::positive(""), p.lateral_stiffness_factor);
  long elements = t.integer("elements", 2, 10000, 40);
  if (elements % 2 != 0)
    t.fail("elements",
           fmt::format("expected an even number (a node at midspan), got {}", elements));
  p.elements = static_cast<int>(elements);
  // A beam whose radius of gyration sqrt(I / A) exceeds its span, or is below 1e-5 of it,
  // is a near-mechanism in one direction (area_m2 = 1e-300 gave 24 modes at 0 Hz).
  for (double factor : {1.0, p.lateral_stiffness_factor}) {
    const double r = std::sqrt(p.I * factor / p.area);
    if (!(r <= p.length && r >= 1e-5 * p.length))
      t.fail(t.has("area_m2") ? "area_m2" : "I_m4",
             fmt::format("I_m4 = {:g}{} and area_m2 = {:g} give a radius of gyration of {:.3g} m "
                         "for a {:g} m span; a beam needs one between 1e-5 x span and the span",
                         p.I, factor == 1.0 ? "" : fmt::format(" (x {:g} laterally)", factor),
                         p.area, r, p.length));
  }
  // First bending frequency of the pinned beam, (pi / L)^2 sqrt(EI / m) / (2 pi) (Clough &
  // Penzien, Dynamics of Structures, 2nd ed., eq. 18-19): outside [1e-3, 1e4] Hz the
  // numbers are not a road bridge, and beyond it they overflow (E_Pa = 1e308: EI = inf).
  const double f1 =
      std::numbers::pi / (2.0 * p.length * p.length) * std::sqrt(p.E * p.I / p.mass_per_length);
  if (!(f1 >= 1e-3 && f1 <= 1e4))
    t.fail("E_Pa", fmt::format("E_Pa = {:g}, I_m4 = {:g}, mass_per_length_kg_m = {:g} and "
                               "length_m = {:g} give a first frequency of {:.3g} Hz; expected "
                               "one in [0.001, 10000] Hz",
                               p.E, p.I, p.mass_per_length, p.length, f1));
  t.finish();
  return bridges::generate_simple_beam(p);
}

const std::map<std::string, BridgeReader>& bridge_readers() {
  static const std::map<std::string, BridgeReader> readers{
      {"simple-beam", read_simple_beam},
      {"cfst-arch", [](const Table& t) { return bridges::generate_cfst_arch(read_cfst_arch(t)); }},
  };
  return readers;
}

std::vector<std::string> bridge_types() {
  std::vector<std::string> names;
  for (const auto& [name, reader] : bridge_readers()) names.push_back(name);
  return names;
}

std::shared_ptr<const bridges::GeneratedBridge> read_bridge(
    const Table& root, std::string* type_out,
    const std::vector<bridges::ProbePoint>& extra_probes) {
  Table t = root.table("bridge");
  std::string type = t.choice("type", bridge_types());
  *type_out = type;
  std::shared_ptr<bridges::GeneratedBridge> bridge;
  try {
    bridge = std::make_shared<bridges::GeneratedBridge>(bridge_readers().at(type)(t));
    // Every generated number is finite and in range, or the scene is told where.
    fem::validate(bridge->model);
    fem::validate_deck(bridge->model, bridge->deck);
  } catch (const InputError& e) {
    if (!e.where().file.empty()) throw;
    throw InputError(t.location(), t.path(),
                     fmt::format("the bridge these values generate is not valid: {}", e.what()));
  }
  for (const auto& p : extra_probes) {
    auto same = [&](const bridges::ProbePoint& q) { return q.name == p.name; };
    auto it = std::find_if(bridge->probes.begin(), bridge->probes.end(), same);
    if (it != bridge->probes.end())
      *it = p;
    else
      bridge->probes.push_back(p);
  }
  return bridge;
}

std::vector<bridges::ProbePoint> read_probes(const Table& root) {
  std::vector<bridges::ProbePoint> out;
  std::set<std::string> names;
  for (const Table& t : root.tables("probes")) {
    bridges::ProbePoint p;
    p.name = t.string("name");
    if (auto why = csv_header_problem(p.name); !why.empty())
      t.fail("name", fmt::format("probe name \"{}\": {}", printable(p.name), why));
    if (!names.insert(p.name).second)
      t.fail("name", fmt::format("probe \"{}\" is defined twice", p.name));
    p.x = t.number("x_m", Range{});
    p.y = t.number("y_m", Range{}, 0.0);
    t.finish();
    out.push_back(p);
  }
  return out;
}

// ---------------------------------------------------------------------------
// Vehicles

VehicleSpec read_vehicle_entry(const Table& t, const bridges::GeneratedBridge& bridge,
                               std::size_t index) {
  VehicleSpec v;
  if (t.has("preset") && t.has("model"))
    t.fail("model", "give either `preset` or an inline [vehicles.model] table, not both");
  if (t.has("preset")) {
    v.preset = t.string("preset");
    try {
      v.model = load_vehicle_preset(v.preset);
    } catch (const InputError& e) {
      // A missing preset is the scene's mistake: point at the scene line.
      if (e.where().file.empty() || e.detail().find("unknown") != std::string::npos)
        t.fail("preset", e.detail().empty() ? std::string(e.what()) : e.detail());
      throw;
    }
  } else if (auto m = t.optional_table("model")) {
    v.model = read_vehicle(*m);
  } else {
    t.fail(
        "preset",
        "expected a vehicle preset name (scenes/vehicles/NAME.toml) or a [vehicles.model] table");
  }
  v.name = t.string("name", v.model.name.empty() ? fmt::format("vehicle-{}", index) : v.model.name);
  if (auto why = csv_header_problem(v.name); !why.empty())
    t.fail("name", fmt::format("vehicle name \"{}\": {}", printable(v.name), why));
  std::string dir = t.choice("direction", {"+x", "-x"}, "+x");
  v.direction = dir == "+x" ? 1 : -1;
  std::vector<std::string> lane_names;
  for (const auto& l : bridge.lanes) lane_names.push_back(l.name);
  v.lane = t.choice("lane", lane_names, bridge.lanes.empty() ? "" : bridge.lanes.front().name);
  double offset = t.number("lane_offset_m", Range::closed(-10.0, 10.0, "m"), 0.0);
  for (const auto& l : bridge.lanes)
    if (l.name == v.lane) v.lane_y = l.y + offset;
  v.start_m = t.number("start_m", Range::closed(-10000.0, 10000.0, "m"), 0.0);
  read_vehicle_motion(t, v);  // speed, acceleration_m_s2, speed_profile
  // Each tyre's distance past the deck entry at t = 0, along the direction of travel.
  const double deck_length = bridge.deck.x_end - bridge.deck.x_start;
  double last = v.start_m, first = v.start_m;
  for (const auto& ty : v.model.tyres) {
    last = std::min(last, v.start_m + ty.position.x());
    first = std::max(first, v.start_m + ty.position.x());
  }
  if (!v.model.tyres.empty() && last >= deck_length)
    t.fail("start_m", fmt::format("start_m = {:g} m puts every tyre past the end of the {:g} m "
                                  "deck: the vehicle never crosses it",
                                  v.start_m, deck_length));
  if (!v.model.tyres.empty() && first > 0.0 && last < deck_length)
    log::warn(
        "{}: {}: the vehicle starts on the deck (a tyre {:g} m past the entry at t = 0): "
        "it is set down on the bridge, not driven onto it",
        t.location("start_m").to_string(), t.key_path("start_m"),
        std::max(0.0, std::min(first, deck_length)));
  if (!bridge.deck.carries(v.lane_y))
    t.fail("lane_offset_m",
           fmt::format("the vehicle centreline at y = {:g} m lies outside the {:g} m wide deck",
                       v.lane_y, bridge.deck.width));
  t.finish();
  return v;
}

// ---------------------------------------------------------------------------
// Analysis, render, Monte Carlo

AnalysisSpec read_analysis(const Table& root) {
  AnalysisSpec a;
  auto opt = root.optional_table("analysis");
  if (!opt) return a;
  const Table& t = *opt;
  a.representation = t.choice("representation", {"modal", "full"}, "modal") == "modal"
                         ? Representation::kModal
                         : Representation::kFull;
  if (t.has("modes") && t.has("max_frequency_hz"))
    t.fail("modes", "give either `modes` (lowest N) or `max_frequency_hz` (all below), not both");
  a.modes = static_cast<int>(t.integer("modes", 1, 5000, 0));
  a.max_frequency_hz =
      t.number("max_frequency_hz", {0.0, 1000.0, true, false, "Hz"}, a.modes > 0 ? 0.0 : 30.0);
  a.damping.ratio = t.number("damping_ratio", {0.0, 0.5, false, false, ""}, 0.02);
  if (t.has("rayleigh_hz")) {
    auto f = t.numbers("rayleigh_hz", Range::positive("Hz"), 2, 2);
    if (!(f[1] > f[0]))
      t.fail("rayleigh_hz",
             fmt::format("expected [f1, f2] with f2 > f1, got [{:g}, {:g}]", f[0], f[1]));
    a.damping.rayleigh_hz = std::make_pair(f[0], f[1]);
  }
  a.newmark_name = t.choice("newmark", {"average-acceleration", "linear-acceleration", "custom"},
                            "average-acceleration");
  if (a.newmark_name == "linear-acceleration")
    a.newmark = integration::NewmarkParameters::linear_acceleration();
  if (a.newmark_name == "custom") {
    a.newmark.beta = t.number("beta", {0.0, 0.5, true, false, ""});
    a.newmark.gamma = t.number("gamma", Range::closed(0.5, 1.0, ""));
  } else if (t.has("beta") || t.has("gamma")) {
    t.fail(t.has("beta") ? "beta" : "gamma",
           "beta and gamma are set only with newmark = \"custom\"");
  }
  a.dt_s = t.number("dt_s", {0.0, 1.0, true, false, "s"}, 0.0);
  a.steps_per_period =
      t.number("steps_per_period", Range::closed(4.0, 1000.0, ""), a.steps_per_period);
  a.tail_s = t.number("tail_s", Range::closed(0.0, 600.0, "s"), 0.0);
  a.output_every = static_cast<int>(t.integer("output_every", 1, 100000, 1));
  a.quasi_static = t.boolean("quasi_static", true);
  a.max_work = t.number("max_work", Range::positive("DOF-steps"), a.max_work);
  a.max_stored_values = t.number("max_stored_values", Range::positive(""), a.max_stored_values);
  t.finish();
  return a;
}

RenderSpec read_render(const Table& root) {
  RenderSpec r;
  auto opt = root.optional_table("render");
  if (!opt) return r;
  const Table& t = *opt;
  static const std::vector<std::string> cameras{"elevation", "three-quarter", "follow",
                                                "tracking",  "deck-close-up", "truck-close-up"};
  r.enabled = t.boolean("enabled", true);
  r.width = static_cast<int>(t.integer("width_px", 16, 7680, r.width));
  r.height = static_cast<int>(t.integer("height_px", 16, 4320, r.height));
  r.msaa = static_cast<int>(t.integer("msaa", 1, 16, r.msaa));
  r.fps = t.number("fps", Range::closed(1.0, 120.0, "frames/s"), r.fps);
  r.camera = t.choice("camera", cameras, r.camera);
  r.amplification = t.number("amplification", Range::non_negative(""), 0.0);
  r.vehicle_amplification =
      t.number("vehicle_amplification", Range::positive(""), r.vehicle_amplification);
  r.duration_s = t.number("duration_s", Range::non_negative("s"), 0.0);
  if (t.has("stills")) {
    r.stills_cameras = t.strings("stills");
    for (const auto& c : r.stills_cameras)
      if (std::find(cameras.begin(), cameras.end(), c) == cameras.end())
        t.fail("stills",
               fmt::format("unknown camera \"{}\"; known: {}", c, fmt::join(cameras, ", ")));
  }
  r.inset = t.boolean("inset", r.inset);
  r.strip = t.boolean("strip", r.strip);
  r.slow_motion = t.number("slow_motion", Range::closed(0.01, 10.0, "x real time"), r.slow_motion);
  r.fast_forward =
      t.number("fast_forward", Range::closed(0.01, 100.0, "x real time"), r.fast_forward);
  r.slow_window_s = t.number("slow_window_s", Range::non_negative("s"), r.slow_window_s);
  if (t.has("time_map")) {
    for (const auto& k : t.tables("time_map")) {
      const double sim = k.number("sim_s", Range::non_negative("s"));
      const double video = k.number("video_s", Range::non_negative("s"));
      if (!r.time_map.empty() &&
          (sim <= r.time_map.back().first || video <= r.time_map.back().second))
        k.fail("sim_s", "time map points must increase in both sim_s and video_s");
      k.finish();
      r.time_map.emplace_back(sim, video);
    }
    if (r.time_map.size() < 2) t.fail("time_map", "give at least two points");
  }
  if (t.has("camera_path")) {
    for (const auto& k : t.tables("camera_path")) {
      CameraKeySpec c;
      c.time_s = k.number("t_s", Range::non_negative("s"));
      if (!r.camera_path.empty() && c.time_s <= r.camera_path.back().time_s)
        k.fail("t_s", "key frame times must increase");
      if (k.has("preset")) c.preset = k.choice("preset", cameras);
      auto point = [&](std::string_view key) -> std::optional<Eigen::Vector3d> {
        if (!k.has(key)) return std::nullopt;
        auto v = k.numbers(key, Range{}, 3, 3);
        return Eigen::Vector3d(v[0], v[1], v[2]);
      };
      c.eye = point("eye_m");
      c.target = point("target_m");
      if (c.preset.empty() && (!c.eye || !c.target))
        k.fail(c.eye ? "target_m" : "eye_m", "give a preset, or both eye_m and target_m");
      if (!c.preset.empty() && (c.eye || c.target))
        k.fail(c.eye ? "eye_m" : "target_m", "give a preset or eye_m and target_m, not both");
      c.fov_deg = k.number("fov_deg", Range::closed(1.0, 120.0, "degrees"), 0.0);
      k.finish();
      r.camera_path.push_back(std::move(c));
    }
  }
  t.finish();
  return r;
}

MonteCarloSpec read_monte_carlo(const Table& root, MonteCarloSpec fallback) {
  auto opt = root.optional_table("monte_carlo");
  if (!opt) return fallback;
  MonteCarloSpec m;
  m.realisations = static_cast<int>(opt->integer("realisations", 1, 10000, fallback.realisations));
  m.first_seed = fallback.first_seed;
  if (opt->has("first_seed"))
    m.first_seed = static_cast<unsigned>(opt->integer("first_seed", 0, 4294967295L));
  else
    opt->accept({"first_seed"});
  opt->finish();
  return m;
}

}  // namespace

CaseSpec read_case(const Table& root, const std::string& name) {
  CaseSpec c;
  c.name = name;
  c.scene_file = root.location().file;
  c.label = root.string("label", name);
  c.description = root.string("description", "");
  root.string("title", "");  // a scene's own title; the study's title wins
  auto probes = read_probes(root);
  c.bridge = read_bridge(root, &c.bridge_type, probes);
  const auto& bridge = *c.bridge;
  auto vehicles = root.tables("vehicles");
  if (vehicles.empty()) root.fail("vehicles", "a scene needs at least one [[vehicles]] entry");
  for (std::size_t i = 0; i < vehicles.size(); ++i)
    c.vehicles.push_back(read_vehicle_entry(vehicles[i], bridge, i));
  std::set<std::string> names;
  for (std::size_t i = 0; i < c.vehicles.size(); ++i)
    if (!names.insert(c.vehicles[i].name).second)
      vehicles[i].fail("name", fmt::format("two vehicles are named \"{}\"", c.vehicles[i].name));
  if (auto road = root.optional_table("road")) {
    RoadInput r = read_road(*road);
    c.road.roughness = r.roughness;
    c.road.features = r.features;
    c.road.patch_length_m = r.patch_length_m;
    c.road.profile_csv = r.profile_csv;
    c.road.class_name = r.class_name;
    c.road.level = r.level;
  }
  c.analysis = read_analysis(root);
  // A refusal for too much work points at what sets the step count: dt_s, or the
  // slowest vehicle's speed.
  if (c.analysis.dt_s > 0) {
    Table a = root.table("analysis");
    c.analysis.work_where = a.location("dt_s");
    c.analysis.work_key = a.key_path("dt_s");
  } else {
    std::size_t slowest = 0;
    for (std::size_t i = 1; i < c.vehicles.size(); ++i)
      if (c.vehicles[i].speed_m_s < c.vehicles[slowest].speed_m_s) slowest = i;
    const Table& v = vehicles[slowest];
    const char* key = v.has("speed_km_h") ? "speed_km_h" : "speed_m_s";
    c.analysis.work_where = v.location(key);
    c.analysis.work_key = v.key_path(key);
  }
  c.render = read_render(root);
  c.monte_carlo = read_monte_carlo(root, {});
  // A crossing of a handful of steps samples nothing (dt_s = 1: one step, every peak 0).
  const double crossing = crossing_time_s(c);
  if (c.analysis.dt_s > 0 && crossing / c.analysis.dt_s < kMinCrossingSteps)
    root.table("analysis")
        .fail("dt_s", fmt::format("dt_s = {:g} s cuts the {:.3g} s crossing into {:.3g} steps; at "
                                  "least {} are needed (leave dt_s out for an automatic step)",
                                  c.analysis.dt_s, crossing, crossing / c.analysis.dt_s,
                                  kMinCrossingSteps));
  // Probes the scene adds must lie on the deck (the generator's are placed there).
  const auto probe_tables = root.tables("probes");
  for (const Table& p : probe_tables) {
    const double x = p.number("x_m", Range{});
    if (x < bridge.deck.x_start || x > bridge.deck.x_end)
      p.fail("x_m", fmt::format("x_m = {:g} m is off the deck, which runs from {:g} to {:g} m", x,
                                bridge.deck.x_start, bridge.deck.x_end));
  }
  if (c.monte_carlo.realisations > 1 && !c.road.roughness)
    root.fail("monte_carlo",
              "several realisations need a random road: add [road] with a roughness class");
  return c;
}

namespace {

// Case names become file and folder names under --out (histories/NAME.csv, frames/NAME/...).
std::string check_case_name(const Table& t, const std::string& key) {
  std::string n = t.string(key);
  bool ok = !n.empty() && std::all_of(n.begin(), n.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.';
  });
  if (!ok)
    t.fail(key, fmt::format("expected a name of letters, digits, '-', '_' or '.', got \"{}\"",
                            printable(n)));
  if (auto why = path_component_problem(n); !why.empty())
    t.fail(key, fmt::format("\"{}\": {}", n, why));
  return n;
}

// The single scene's case name: given as `name`, or the file's stem.
std::string check_scene_name(const Table& root, const fs::path& path) {
  const bool given = root.has("name");
  std::string n = root.string("name", path.stem().string());
  if (auto why = path_component_problem(n); !why.empty())
    root.fail("name", fmt::format("{}\"{}\" names the output files: {}",
                                  given ? "" : "the scene file's name ", printable(n), why));
  return n;
}

}  // namespace

StudySpec load_study(const fs::path& path) { return load_study(path, scene::disk_files()); }

StudySpec load_study(const fs::path& path, const scene::FileSource& source) {
  auto doc = scene::Document::load(path, source);
  Table root = doc->root();
  StudySpec s;
  s.scene_file = path;
  if (!root.has("cases")) {
    s.is_study = false;
    s.title = root.string("title", path.stem().string());
    std::string name = check_scene_name(root, path);
    s.cases.push_back(read_case(root, name));
    const SweepSpec sweep = read_sweep(root);
    root.finish();
    check_work(s.cases.back(), estimate_work(s.cases.back()));
    apply_sweep(s, sweep);
    return s;
  }
  s.is_study = true;
  s.title = root.string("title", path.stem().string());
  s.assumptions = root.strings("assumptions");
  MonteCarloSpec study_mc = read_monte_carlo(root, {});
  bool study_sets_mc = root.has("monte_carlo");
  std::set<std::string> names;
  auto entries = root.tables("cases");
  if (entries.empty()) root.fail("cases", "a study needs at least one [[cases]] entry");
  // Scenes shared by several cases are read once.
  std::map<fs::path, std::shared_ptr<scene::Document>> docs;
  for (const Table& e : entries) {
    std::string name = check_case_name(e, "name");
    if (!names.insert(name).second) e.fail("name", fmt::format("case \"{}\" appears twice", name));
    // frames/side-by-side and animation/side-by-side.mp4 belong to the paired animation.
    if (name == "side-by-side")
      e.fail("name", "\"side-by-side\" is reserved for the paired animation's files");
    // road/NAME-psd.csv of one case must not be road/NAME.csv of another.
    for (const auto& other : names)
      if (other + "-psd" == name || name + "-psd" == other)
        e.fail("name", fmt::format("cases \"{}\" and \"{}\" would both write road/{}.csv", other,
                                   name, name.size() > other.size() ? name : other));
    Table base = root;
    if (e.has("scene")) {
      fs::path scene_path = e.file_path("scene");
      auto& d = docs[scene_path];
      if (!d) {
        try {
          d = scene::Document::load(scene_path, source);
        } catch (const InputError& err) {
          if (err.where().file == scene_path.string() && err.where().line == 0)
            e.fail("scene", err.detail());
          throw;
        }
      }
      base = d->root();
    } else if (!root.has("bridge")) {
      e.fail("scene", "expected the case's scene file (or a [bridge] in the study file itself)");
    }
    Table merged = base;
    if (auto set = e.optional_table("set")) merged = Table::overlay(*set, base);
    CaseSpec c = read_case(merged, name);
    if (e.has("label")) c.label = e.string("label");
    if (e.has("description")) c.description = e.string("description");
    if (auto v = e.optional_number("vehicle_speed_m_s", {0.0, 1000.0, true, false, "m/s"})) {
      for (auto& vs : c.vehicles) vs.speed_m_s = *v;
      if (!(c.analysis.dt_s > 0)) {
        c.analysis.work_where = e.location("vehicle_speed_m_s");
        c.analysis.work_key = e.key_path("vehicle_speed_m_s");
      }
    }
    if (study_sets_mc) c.monte_carlo = study_mc;
    check_work(c, estimate_work(c));
    e.finish();
    // Keys of the case's scene that no reader asked for; a study file holding the scene
    // itself also has the study's keys, read below.
    merged.accept({"cases", "schemes", "baseline", "paper", "side_by_side", "monte_carlo",
                   "assumptions", "title", "sweep"});
    merged.finish();
    s.cases.push_back(std::move(c));
  }
  s.baseline = root.string("baseline", s.cases.front().name);
  if (!names.count(s.baseline))
    root.fail("baseline", fmt::format("no case is named \"{}\"", s.baseline));
  for (const Table& t : root.tables("schemes")) {
    SchemeSpec sc;
    sc.name = check_case_name(t, "name");
    sc.label = t.string("label", sc.name);
    sc.cases = t.strings("cases");
    if (sc.cases.empty()) t.fail("cases", "a scheme needs at least one case");
    for (const auto& n : sc.cases)
      if (!names.count(n)) t.fail("cases", fmt::format("no case is named \"{}\"", n));
    t.finish();
    s.schemes.push_back(sc);
  }
  if (auto paper = root.optional_table("paper")) {
    s.paper_source = paper->string("source");
    for (const Table& v : paper->tables("values")) {
      std::string n = v.string("case");
      if (!names.count(n)) v.fail("case", fmt::format("no case is named \"{}\"", n));
      PaperValues pv;
      pv.deflection_min_m = v.number("deflection_min_m", Range::closed(-10.0, 0.0, "m"));
      pv.velocity_absmax_m_s = v.number("velocity_absmax_m_s", Range::non_negative("m/s"));
      pv.acceleration_absmax_m_s2 =
          v.number("acceleration_absmax_m_s2", Range::non_negative("m/s^2"));
      v.finish();
      s.paper_values[n] = pv;
    }
    paper->finish();
  }
  if (auto r = root.optional_table("side_by_side")) {
    s.side_by_side = r->string("case");
    if (!names.count(s.side_by_side))
      r->fail("case", fmt::format("no case is named \"{}\"", s.side_by_side));
    r->finish();
  }
  const SweepSpec sweep = read_sweep(root);
  // Scene keys of a study file that holds the shared scene itself were checked per case.
  root.accept({"bridge", "vehicles", "road", "analysis", "render", "probes", "label", "description",
               "name"});
  root.finish();
  apply_sweep(s, sweep);
  return s;
}

fs::path default_study_path() { return data_file("scenes/shenyang-arch/study.toml"); }

}  // namespace vbi::simulation
