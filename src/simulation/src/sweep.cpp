#include "vbi/simulation/sweep.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <set>

#include "vbi/core/error.h"
#include "vbi/core/output_paths.h"
#include "vbi/simulation/comparison.h"
#include "vbi/simulation/vehicle_input.h"
#include "vbi/simulation/work_estimate.h"

namespace vbi::simulation {

using nlohmann::json;
using scene::Range;
using scene::Table;

namespace {

// A sweep larger than this is a typo (a step of 0.001 km/h), not a study.
constexpr std::size_t kMaxSweepPoints = 10000;

std::string number_text(double v) { return fmt::format("{:g}", v); }

// A list [a, b, c] or an inclusive range {from, to, step}.
std::vector<double> read_number_list(const Table& t, const std::string& key, const Range& range,
                                     bool integers) {
  std::vector<double> out;
  if (t.is_table(key)) {
    Table r = t.table(key);
    const double from = r.number("from", range);
    const double to = r.number("to", range);
    const double step = r.number("step", Range::positive(range.unit));
    if (to < from) r.fail("to", fmt::format("expected to >= from ({:g}), got {:g}", from, to));
    const double count = std::floor((to - from) / step + 1e-9) + 1.0;
    if (count > static_cast<double>(kMaxSweepPoints))
      r.fail("step", fmt::format("from {:g} to {:g} by {:g} gives {:.3g} values; at most {}", from,
                                 to, step, count, kMaxSweepPoints));
    for (long i = 0; i < static_cast<long>(count); ++i) out.push_back(from + step * i);
    r.finish();
  } else {
    out = t.numbers(key, range, 1);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (integers && out[i] != std::floor(out[i]))
      throw InputError(t.location(key), fmt::format("{}[{}]", t.key_path(key), i),
                       fmt::format("expected a whole number, got {:g}", out[i]));
    for (std::size_t j = 0; j < i; ++j)
      if (out[j] == out[i])
        throw InputError(t.location(key), fmt::format("{}[{}]", t.key_path(key), i),
                         fmt::format("{:g} is listed twice", out[i]));
  }
  return out;
}

std::vector<std::string> read_string_list(const Table& t, const std::string& key,
                                          const std::vector<std::string>& allowed = {}) {
  auto out = t.strings(key);
  if (out.empty()) t.fail(key, "expected a non-empty array of strings");
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), out[i]) == allowed.end())
      throw InputError(t.location(key), fmt::format("{}[{}]", t.key_path(key), i),
                       fmt::format("expected one of {}, got \"{}\"",
                                   fmt::format("\"{}\"", fmt::join(allowed, "\", \"")), out[i]));
    for (std::size_t j = 0; j < i; ++j)
      if (out[j] == out[i])
        throw InputError(t.location(key), fmt::format("{}[{}]", t.key_path(key), i),
                         fmt::format("\"{}\" is listed twice", out[i]));
  }
  return out;
}

// The part of a generated case name that shows one swept value.
std::string name_part(const std::string& key, const std::string& value) {
  if (key == "speed_km_h") return value + "kmh";
  if (key == "speed_m_s") return value + "ms";
  if (key == "direction") return value == "+x" ? "plus-x" : "minus-x";
  if (key == "roughness_class") return "class" + value;
  if (key == "seed") return "seed" + value;
  if (key == "realisations") return "r" + value;
  return value;  // vehicle preset, lane: their own names
}

[[noreturn]] void fail_at(const SweepDimension& d, std::size_t i, const std::string& message) {
  throw InputError(d.where, fmt::format("{}[{}]", d.key_path, i), message);
}

// Applies value `i` of dimension `d` to case `c`.
void apply_value(CaseSpec& c, const SweepDimension& d, std::size_t i) {
  const std::string& key = d.key;
  const std::string& value = d.values[i];
  if (key == "speed_km_h" || key == "speed_m_s") {
    const double v = key == "speed_km_h" ? d.numbers[i] / 3.6 : d.numbers[i];
    for (auto& vs : c.vehicles) {
      if (!vs.profile_station_m.empty())
        fail_at(d, i,
                fmt::format("case \"{}\": vehicle \"{}\" follows a [speed_profile], which a swept "
                            "speed cannot replace",
                            c.name, vs.name));
      vs.speed_m_s = v;
    }
    // A refusal for too much work now points at the swept speed.
    if (!(c.analysis.dt_s > 0)) {
      c.analysis.work_where = d.where;
      c.analysis.work_key = fmt::format("{}[{}]", d.key_path, i);
    }
  } else if (key == "vehicle") {
    vehicle::VehicleModel model;
    try {
      model = load_vehicle_preset(value);
    } catch (const InputError& e) {
      fail_at(d, i, e.detail().empty() ? std::string(e.what()) : e.detail());
    }
    for (auto& vs : c.vehicles) {
      vs.preset = value;
      vs.model = model;
    }
  } else if (key == "lane") {
    const auto& lanes = c.bridge->lanes;
    auto it = std::find_if(lanes.begin(), lanes.end(),
                           [&](const bridges::Lane& l) { return l.name == value; });
    if (it == lanes.end()) {
      std::vector<std::string> names;
      for (const auto& l : lanes) names.push_back(l.name);
      fail_at(
          d, i,
          fmt::format("case \"{}\": the bridge has no lane \"{}\"; its lanes: {}", c.name, value,
                      names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
    }
    for (auto& vs : c.vehicles) {
      double old_y = 0;
      for (const auto& l : lanes)
        if (l.name == vs.lane) old_y = l.y;
      vs.lane_y = it->y + (vs.lane_y - old_y);  // keeps the vehicle's lane_offset_m
      vs.lane = value;
      if (!c.bridge->deck.carries(vs.lane_y))
        fail_at(d, i,
                fmt::format("case \"{}\": in lane \"{}\" vehicle \"{}\" runs at y = {:g} m, "
                            "outside the {:g} m wide deck",
                            c.name, value, vs.name, vs.lane_y, c.bridge->deck.width));
    }
  } else if (key == "direction") {
    for (auto& vs : c.vehicles) vs.direction = value == "+x" ? 1 : -1;
  } else if (key == "roughness_class" || key == "seed" || key == "realisations") {
    const bool random = c.road.roughness.has_value() && c.road.profile_csv.empty();
    if (!random && !(key == "realisations" && d.numbers[i] == 1))
      fail_at(d, i,
              fmt::format("case \"{}\" has no random road: sweeping {} needs [road] with a "
                          "roughness class or gd_n0_m3",
                          c.name, key));
    if (key == "roughness_class") {
      const road::Level level = c.road.level == "lower"   ? road::Level::kLower
                                : c.road.level == "upper" ? road::Level::kUpper
                                                          : road::Level::kGeometricMean;
      c.road.class_name = value;
      if (c.road.level.empty()) c.road.level = "geometric-mean";
      c.road.roughness->gd_n0 = road::iso8608_gd_n0(value[0], level);
    } else if (key == "seed") {
      c.monte_carlo.first_seed = static_cast<unsigned>(d.numbers[i]);
    } else {
      c.monte_carlo.realisations = static_cast<int>(d.numbers[i]);
    }
  }
}

}  // namespace

std::size_t SweepSpec::points() const {
  std::size_t n = 1;
  for (const auto& d : dimensions) n *= d.values.size();
  return n;
}

SweepSpec read_sweep(const Table& root) {
  SweepSpec s;
  auto opt = root.optional_table("sweep");
  if (!opt) return s;
  const Table& t = *opt;
  if (t.has("speed_km_h") && t.has("speed_m_s"))
    t.fail("speed_m_s", "give either speed_km_h or speed_m_s, not both");
  auto add = [&](const std::string& key, std::vector<std::string> values,
                 std::vector<double> numbers) {
    SweepDimension d;
    d.key = key;
    d.values = std::move(values);
    d.numbers = std::move(numbers);
    d.where = t.location(key);
    d.key_path = t.key_path(key);
    s.dimensions.push_back(std::move(d));
  };
  auto numeric = [&](const std::string& key, const Range& range, bool integers) {
    if (!t.has(key)) return;
    auto v = read_number_list(t, key, range, integers);
    std::vector<std::string> text;
    for (double x : v) text.push_back(number_text(x));
    add(key, text, v);
  };
  auto strings = [&](const std::string& key, const std::vector<std::string>& allowed) {
    if (!t.has(key)) return;
    add(key, read_string_list(t, key, allowed), {});
  };
  // The naming order: what a reader looks for first comes first.
  numeric("speed_km_h", {0.0, 500.0, true, false, "km/h"}, false);
  numeric("speed_m_s", {0.0, 1000.0, true, false, "m/s"}, false);
  strings("vehicle", {});
  strings("lane", {});
  strings("direction", {"+x", "-x"});
  strings("roughness_class", {"A", "B", "C", "D", "E", "F", "G", "H"});
  numeric("seed", Range::closed(0.0, 4294967295.0, ""), true);
  numeric("realisations", Range::closed(1.0, 10000.0, ""), true);
  t.finish();
  if (s.dimensions.empty())
    t.fail("speed_km_h",
           "a [sweep] needs at least one of speed_km_h, speed_m_s, vehicle, lane, direction, "
           "roughness_class, seed, realisations");
  double points = 1;
  for (const auto& d : s.dimensions) points *= static_cast<double>(d.values.size());
  if (points > static_cast<double>(kMaxSweepPoints))
    t.fail(s.dimensions.back().key,
           fmt::format("the sweep has {:.3g} points; at most {}", points, kMaxSweepPoints));
  return s;
}

std::vector<CaseSpec> expand_sweep(const CaseSpec& base, const SweepSpec& sweep) {
  std::vector<CaseSpec> out;
  const std::size_t n = sweep.points();
  for (std::size_t p = 0; p < n; ++p) {
    CaseSpec c = base;
    SweepPointSpec point;
    point.base_case = base.name;
    point.point = p;
    std::string name = base.name;
    // Mixed radix, the first dimension the most significant digit.
    std::size_t rest = p, stride = n;
    for (const auto& d : sweep.dimensions) {
      stride /= d.values.size();
      const std::size_t i = rest / stride;
      rest %= stride;
      apply_value(c, d, i);
      point.values.emplace_back(d.key, d.values[i]);
      name.push_back('@');
      name += name_part(d.key, d.values[i]);
    }
    if (auto why = path_component_problem(name); !why.empty())
      throw InputError(
          sweep.dimensions.front().where, sweep.dimensions.front().key_path,
          fmt::format("the generated case name \"{}\" cannot name files: {}", name, why));
    c.name = name;
    point.speed_km_h = c.vehicles.empty() ? 0.0 : c.vehicles.front().speed_m_s * 3.6;
    // The value as written, not as converted back from m/s (60 km/h, not 60.000000000000014).
    for (std::size_t k = 0; k < sweep.dimensions.size(); ++k)
      if (sweep.dimensions[k].key == "speed_km_h")
        point.speed_km_h = std::stod(point.values[k].second);
    c.label = base.label;
    for (const auto& [key, value] : point.values) c.label += " @ " + name_part(key, value);
    c.sweep = point;
    check_work(c, estimate_work(c));
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

// The first point of `base_name`'s sweep whose first vehicle runs at the base scene's own
// speed (other swept keys at their first value), else the middle of the sweep: a paper's
// single-speed case stays the one shown where the sweep is shown at one speed.
std::size_t reference_point(const StudySpec& study, const std::string& base_name,
                            const std::vector<CaseSpec>& generated) {
  const CaseSpec* base = nullptr;
  for (const auto& c : study.cases)
    if (c.name == base_name) base = &c;
  std::size_t points = 0;
  for (const auto& c : generated)
    if (c.sweep && c.sweep->base_case == base_name) {
      ++points;
      if (base && !base->vehicles.empty() && !c.vehicles.empty() &&
          std::abs(c.vehicles.front().speed_m_s - base->vehicles.front().speed_m_s) <=
              1e-9 * base->vehicles.front().speed_m_s)
        return c.sweep->point;
    }
  return points / 2;
}

}  // namespace

void apply_sweep(StudySpec& study, const SweepSpec& sweep) {
  if (sweep.dimensions.empty()) return;
  std::vector<CaseSpec> cases;
  std::map<std::string, std::vector<std::string>> generated;  // base name -> its points
  for (const auto& base : study.cases) {
    study.sweep_base_cases.push_back(base.name);
    for (auto& c : expand_sweep(base, sweep)) {
      generated[base.name].push_back(c.name);
      cases.push_back(std::move(c));
    }
  }
  for (const auto& d : sweep.dimensions) study.sweep_dimensions.emplace_back(d.key, d.values);
  const std::string base_name = study.is_study ? study.baseline : study.cases.front().name;
  study.sweep_reference_point = reference_point(study, base_name, cases);
  study.cases = std::move(cases);
  // A sweep is compared point by point (vbi::simulation::run_study pairs each case with
  // the baseline at the same point); the baseline named here is its first point.
  study.is_study = true;
  study.baseline = generated.at(base_name).front();
  for (auto& s : study.schemes) {
    std::vector<std::string> names;
    for (const auto& n : s.cases)
      for (const auto& g : generated.at(n)) names.push_back(g);
    s.cases = names;
  }
  if (!study.side_by_side.empty())
    study.side_by_side = generated.at(study.side_by_side).at(study.sweep_reference_point);
  // The paper's values belong to its single-speed cases, not to sweep points.
  study.paper_values.clear();
  study.paper_source.clear();
}

namespace {

// Every realisation's value of `field` at `probe` in a summary case entry: the
// realisations block's values when the case ran several, else the primary's.
std::vector<double> realisation_values(const json& c, const std::string& probe,
                                       const std::string& field) {
  std::vector<double> out;
  if (c.contains("realisations") && c["realisations"].contains(probe) &&
      c["realisations"][probe].contains(field)) {
    for (const auto& v : c["realisations"][probe][field]["values"])
      out.push_back(v.is_number() ? v.get<double>() : std::nan(""));
    return out;
  }
  const auto& p = c["probes"][probe];
  if (p.contains(field) && p[field].is_number()) out.push_back(p[field].get<double>());
  return out;
}

}  // namespace

json sweep_summary(const StudySpec& study, const json& cases) {
  if (study.sweep_dimensions.empty()) return nullptr;
  json s;
  json dims = json::array();
  std::size_t points = 1;
  for (const auto& [key, values] : study.sweep_dimensions) {
    dims.push_back({{"key", key}, {"values", values}});
    points *= values.size();
  }
  s["dimensions"] = dims;
  s["points"] = points;
  s["base_cases"] = study.sweep_base_cases;
  s["reference_point"] = study.sweep_reference_point;
  // A curve per base case, per combination of the dimensions other than speed, seed and
  // realisation count, per probe: the seed points at one speed pool their realisations.
  struct Key {
    std::string base, group;
    bool operator<(const Key& o) const { return std::tie(base, group) < std::tie(o.base, o.group); }
  };
  std::map<Key, std::map<double, std::vector<const json*>>> groups;
  std::vector<Key> order;
  for (const auto& c : cases) {
    if (!c.contains("sweep")) continue;
    const auto& sw = c["sweep"];
    std::string group;
    for (const auto& [key, value] : sw["values"].items())
      if (key != "speed_km_h" && key != "speed_m_s" && key != "seed" && key != "realisations")
        group += (group.empty() ? "" : "@") + name_part(key, value.get<std::string>());
    Key k{sw["base_case"].get<std::string>(), group};
    if (!groups.count(k)) order.push_back(k);
    groups[k][sw["speed_km_h"].get<double>()].push_back(&c);
  }
  json curves = json::array();
  for (const auto& k : order) {
    const auto& by_speed = groups[k];
    const json& first = *by_speed.begin()->second.front();
    for (const auto& [probe, unused] : first["probes"].items()) {
      json curve = {{"base_case", k.base}, {"group", k.group}, {"probe", probe}};
      std::vector<double> speeds;
      json names = json::array();
      json count = json::array();
      std::map<std::string, std::pair<json, json>> stats;  // field -> (means, stds)
      const std::vector<std::pair<std::string, std::string>> fields{
          {"daf", "daf"}, {"acceleration_absmax_m_s2", "acceleration_absmax_m_s2"}};
      std::map<std::string, std::pair<double, double>> worst;  // field -> (mean, speed)
      for (const auto& [speed, entries] : by_speed) {
        speeds.push_back(speed);
        json ns = json::array();
        for (const json* e : entries) ns.push_back((*e)["name"]);
        names.push_back(ns);
        for (const auto& [field, out_name] : fields) {
          std::vector<double> all;
          for (const json* e : entries)
            for (double v : realisation_values(*e, probe, field)) all.push_back(v);
          bool finite = !all.empty();
          for (double v : all) finite = finite && std::isfinite(v);
          auto& [means, stds] = stats[out_name];
          if (!finite) {
            means.push_back(nullptr);
            stds.push_back(nullptr);
            continue;
          }
          const auto st = comparison::sample_stats(all);
          means.push_back(st.mean);
          stds.push_back(st.std);
          if (field == "daf") count.push_back(all.size());
          auto w = worst.find(out_name);
          if (w == worst.end() || st.mean > w->second.first) worst[out_name] = {st.mean, speed};
        }
        if (count.size() < speeds.size()) {
          std::size_t n = 0;
          for (const json* e : entries)
            n += realisation_values(*e, probe, "acceleration_absmax_m_s2").size();
          count.push_back(n);
        }
      }
      curve["speed_km_h"] = speeds;
      curve["cases"] = names;
      curve["realisations"] = count;
      json w = json::object();
      for (const auto& [field, ms] : stats) {
        curve[field] = {{"mean", ms.first}, {"std", ms.second}};
        if (worst.count(field))
          w[field] = {{"speed_km_h", worst[field].second}, {"mean", worst[field].first}};
      }
      curve["worst"] = w;
      curves.push_back(curve);
    }
  }
  s["curves"] = curves;
  return s;
}

}  // namespace vbi::simulation
