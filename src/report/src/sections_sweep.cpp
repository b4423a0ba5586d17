// The sweep section: DAF and peak acceleration against speed, per scheme and per probe,
// from summary.json's "sweep.curves" (vbi::simulation::sweep_summary; the fields are in
// docs/results-format.md). Each case's mean over its realisations is a solid line; the
// mean +- 1 standard deviation are its thin dashed edges; the worst speed (largest mean)
// is marked on the line and named in the table below the charts.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "html.h"
#include "sections.h"
#include "vbi/report/svg_plot.h"

namespace vbi::report {

namespace {

using json = nlohmann::ordered_json;

struct Measure {
  const char* key;   ///< curve member
  const char* name;  ///< display name
  const char* axis;  ///< y-axis label
  const char* short_name;
};

constexpr Measure kMeasures[2] = {
    {"daf", "dynamic amplification factor", "DAF = w_min / w_static,min (-)", "DAF"},
    {"acceleration_absmax_m_s2", "peak vertical acceleration", "peak |a| (m/s^2)", "peak |a|"},
};

// A curve's series of `field` ("mean" or "std"), NaN where the summary has null.
std::vector<double> values(const json& curve, const char* measure, const char* field) {
  std::vector<double> out;
  if (!curve.contains(measure)) return out;
  for (const auto& v : curve[measure][field])
    out.push_back(v.is_number() ? v.get<double>() : std::nan(""));
  return out;
}

// The label of a base case: the study's label of its first sweep point, less the " @ ..."
// suffix the sweep adds.
std::string base_label(const Results& r, const json& curve) {
  const auto& names = curve["cases"];
  if (names.empty() || names[0].empty()) return curve["base_case"].get<std::string>();
  const Case* c = r.find_any_case(names[0][0].get<std::string>());
  std::string label = c ? c->label : curve["base_case"].get<std::string>();
  if (auto at = label.find(" @ "); at != std::string::npos) label.resize(at);
  const std::string group = curve["group"].get<std::string>();
  return group.empty() ? label : label + " (" + group + ")";
}

int colour_of_curve(const Results& r, const json& curve) {
  const auto& names = curve["cases"];
  if (names.empty() || names[0].empty()) return 0;
  return r.colour_of(names[0][0].get<std::string>());
}

bool curve_in(const json& curve, const std::set<std::string>& cases) {
  for (const auto& at_speed : curve["cases"])
    for (const auto& n : at_speed)
      if (cases.count(n.get<std::string>())) return true;
  return false;
}

std::string chart(const Results& r, const std::vector<const json*>& curves, const Measure& m,
                  const std::string& probe, const std::string& id, const std::string& scope) {
  LinePlot plot;
  plot.x_label = "vehicle speed (km/h)";
  plot.y_label = m.axis;
  plot.width = 880;
  plot.height = 300;
  plot.title = fmt::format("{} against speed at {}{}", m.name, probe, scope);
  bool any = false;
  for (const json* c : curves) {
    const auto speeds = (*c)["speed_km_h"].get<std::vector<double>>();
    const auto mean = values(*c, m.key, "mean");
    const auto sd = values(*c, m.key, "std");
    if (mean.size() != speeds.size() || sd.size() != speeds.size()) continue;
    // Only the speeds with a value (a DAF needs the quasi-static crossing).
    LineSeries centre, upper, lower;
    for (std::size_t i = 0; i < speeds.size(); ++i) {
      if (!std::isfinite(mean[i])) continue;
      centre.x.push_back(speeds[i]);
      centre.y.push_back(mean[i]);
      upper.x.push_back(speeds[i]);
      upper.y.push_back(mean[i] + sd[i]);
      lower.x.push_back(speeds[i]);
      lower.y.push_back(mean[i] - sd[i]);
    }
    if (centre.x.empty()) continue;
    any = true;
    const int colour = colour_of_curve(r, *c);
    centre.label = base_label(r, *c);
    centre.colour = colour;
    centre.width = 2.0;
    centre.peak = 1;  // the worst speed: the largest mean
    for (LineSeries* edge : {&upper, &lower}) {
      edge->colour = colour;
      edge->dash = 1;
      edge->width = 0.9;
      edge->in_legend = false;
    }
    plot.series.push_back(std::move(upper));
    plot.series.push_back(std::move(lower));
    plot.series.push_back(std::move(centre));
  }
  if (!any) return "";
  // Room right of the last speed for the worst-speed marker's label.
  double lo = 1e300, hi = -1e300;
  for (const auto& s : plot.series)
    for (double x : s.x) lo = std::min(lo, x), hi = std::max(hi, x);
  if (hi > lo) {
    plot.x_min = lo;
    plot.x_max = hi + 0.06 * (hi - lo);
  }
  return figure(
      id, render_line_plot(plot),
      fmt::format("{} at <code>{}</code> against speed{}: mean over the road "
                  "realisations (solid), mean &plusmn; 1 SD (dashed); the marker is the "
                  "worst speed.",
                  esc(std::string(1, static_cast<char>(std::toupper(m.name[0]))) + (m.name + 1)),
                  esc(probe), esc(scope)));
}

}  // namespace

std::string section_sweep(Results& r) {
  const json& root = r.root_json;
  if (!root.contains("sweep") || !root["sweep"].contains("curves")) return "";
  const json& sweep = root["sweep"];
  const json& curves = sweep["curves"];
  if (curves.empty()) return "";
  std::string html;
  std::vector<std::string> dims;
  for (const auto& d : sweep["dimensions"])
    dims.push_back(
        fmt::format("{} ({} values)", code(d["key"].get<std::string>()), d["values"].size()));
  std::string joined;
  for (std::size_t i = 0; i < dims.size(); ++i) joined += (i ? " &times; " : "") + dims[i];
  html += fmt::format(
      "<p>The sweep runs {} base case{} over {}: {} cases. Each point of a curve pools every "
      "road realisation at that speed.{}</p>\n",
      sweep["base_cases"].size(), sweep["base_cases"].size() == 1 ? "" : "s", joined,
      r.sweep_cases.empty() ? r.cases.size() : r.sweep_cases.size(),
      r.sweep_point.empty()
          ? ""
          : fmt::format(" The other sections show every case at one point of the sweep, {}; "
                        "summary.json holds all of them.",
                        esc(r.sweep_point)));

  // The groups of curves drawn together: the baseline with each scheme's cases, or all of
  // them when the study has no schemes.
  std::string baseline_base;
  if (const Case* b = r.find_case(r.baseline)) {
    const auto& j = r.root_json["cases"];
    for (const auto& c : j)
      if (c["name"] == b->name && c.contains("sweep"))
        baseline_base = c["sweep"]["base_case"].get<std::string>();
  }
  struct Group {
    std::string id, scope;
    std::set<std::string> cases;  // generated case names; empty: every curve
  };
  std::vector<Group> groups;
  const auto& schemes = r.sweep_schemes.empty() ? r.schemes : r.sweep_schemes;
  if (schemes.empty()) {
    groups.push_back({"all", "", {}});
  } else {
    for (const auto& s : schemes)
      groups.push_back({s.name, " (" + s.label + ")", {s.cases.begin(), s.cases.end()}});
  }
  std::vector<std::string> probes;
  for (const auto& c : curves) {
    const auto p = c["probe"].get<std::string>();
    if (std::find(probes.begin(), probes.end(), p) == probes.end()) probes.push_back(p);
  }
  // The study's main probe first.
  if (auto it = std::find(probes.begin(), probes.end(), r.probe); it != probes.end())
    std::rotate(probes.begin(), it, it + 1);
  for (const auto& g : groups) {
    if (!g.scope.empty())
      html += fmt::format("<h3>{}</h3>\n", esc(g.scope.substr(2, g.scope.size() - 3)));
    for (const auto& probe : probes) {
      std::vector<const json*> chosen;
      for (const auto& c : curves) {
        if (c["probe"] != probe) continue;
        const bool is_base = c["base_case"] == baseline_base;
        if (g.cases.empty() || is_base || curve_in(c, g.cases)) chosen.push_back(&c);
      }
      for (const auto& m : kMeasures)
        html += chart(
            r, chosen, m, probe,
            fmt::format("sweep-{}-{}-{}", g.id, probe, m.key == kMeasures[0].key ? "daf" : "acc"),
            g.scope);
    }
  }
  // The worst speed of every curve, in one table.
  Table t({"case", "probe", "worst speed for DAF", "mean DAF there", "worst speed for peak |a|",
           "mean peak |a| there (m/s^2)"});
  for (const auto& c : curves) {
    const json& w = c["worst"];
    auto cell = [&](const char* key, const char* field) -> std::string {
      if (!w.contains(key)) return "&ndash;";
      const double v = w[key][field].get<double>();
      return std::string(field) == "speed_km_h" ? num(v) + " km/h" : num(v);
    };
    t.row(
        {swatch(colour_of_curve(r, c)) + esc(base_label(r, c)), code(c["probe"].get<std::string>()),
         cell("daf", "speed_km_h"), cell("daf", "mean"),
         cell("acceleration_absmax_m_s2", "speed_km_h"), cell("acceleration_absmax_m_s2", "mean")},
        {false, false, true, true, true, true});
  }
  t.caption("The worst speed of each case: where the mean over the realisations is largest.");
  html += t.html();
  return html;
}

}  // namespace vbi::report
