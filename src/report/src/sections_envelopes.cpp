// Envelopes along the deck: per case, the most negative deflection and the largest
// |acceleration| at every station of the loaded lane over the crossing
// (envelopes/CASE.csv, docs/results-format.md), drawn per scheme against the baseline.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "analysis.h"
#include "html.h"
#include "sections.h"
#include "vbi/report/svg_plot.h"

namespace vbi::report {

namespace {

constexpr const char* kBackdrop = "#9a9a9a";  // the baseline behind a scheme, as elsewhere

struct EnvelopeData {
  std::vector<double> x, w_min, w_max, a_max;
};

std::optional<EnvelopeData> read_envelope(Results& r, const Case& c) {
  auto rel = c.json["envelope"]["csv"].string();
  if (!rel) return std::nullopt;
  auto p = r.inside(*rel, "envelope.csv");
  if (!p) return std::nullopt;
  if (!std::filesystem::exists(*p)) {
    r.note(fmt::format("{} is missing: no envelopes for case '{}'", *rel, c.name));
    return std::nullopt;
  }
  CsvTable t = read_csv(*p);
  const auto *x = t.column("x_m"), *wn = t.column("w_min_m"), *wx = t.column("w_max_m"),
             *a = t.column("a_absmax_m_s2");
  if (!x || !wn || !wx || !a) {
    r.note(fmt::format("{} lacks x_m, w_min_m, w_max_m or a_absmax_m_s2", *rel));
    return std::nullopt;
  }
  return EnvelopeData{*x, *wn, *wx, *a};
}

// The span each x lies in, "span k" (1-based), or "" without spans.
std::string span_of(const std::vector<double>& edges, double x) {
  if (edges.size() < 3) return {};
  for (std::size_t k = 0; k + 1 < edges.size(); ++k)
    if (x >= edges[k] - 1e-9 && x <= edges[k + 1] + 1e-9) return fmt::format("span {}", k + 1);
  return {};
}

std::vector<VerticalMarker> span_markers(const std::vector<double>& edges) {
  std::vector<VerticalMarker> m;
  for (std::size_t k = 1; k + 1 < edges.size(); ++k)
    m.push_back({edges[k], fmt::format("{}|{}", k, k + 1)});
  return m;
}

struct Extreme {
  double value = 0, x = 0;
};

// The largest magnitude of `v` and where it is, over stations with lo <= x <= hi.
Extreme extreme(const std::vector<double>& x, const std::vector<double>& v, double lo = -1e300,
                double hi = 1e300) {
  Extreme e;
  for (std::size_t i = 0; i < x.size() && i < v.size(); ++i)
    if (x[i] >= lo && x[i] <= hi && std::isfinite(v[i]) && std::abs(v[i]) > std::abs(e.value))
      e = {v[i], x[i]};
  return e;
}

// The deck ends carry the wheels' run-on and run-off (the road ends there), so their
// accelerations can dominate the deck-wide worst; the table also gives the worst this far
// inside the deck.
constexpr double kEndMargin_m = 5.0;

}  // namespace

std::string section_envelopes(Results& r) {
  std::map<std::string, EnvelopeData> env;
  for (const auto& c : r.cases)
    if (auto e = read_envelope(r, c)) env[c.name] = std::move(*e);
  if (env.empty()) return {};
  const Case& base = r.reference_case();
  const std::vector<double> edges = span_edges(base);
  const auto every = static_cast<long>(base.json["envelope"]["every_steps"].number().value_or(1));
  const double y = base.json["envelope"]["y_m"].number().value_or(0);

  std::string h = fmt::format(
      "<p>At every one of {} stations along the first vehicle's lane (y = {} m), the most "
      "negative deflection and the largest |vertical acceleration| over the whole crossing "
      "of the primary road realisation: where on the deck each scheme helps, not only at "
      "<code>{}</code>. Sampled {}.{}</p>\n",
      env.begin()->second.x.size(), num(y), esc(r.probe),
      every <= 1 ? std::string("at every time step, as the probe peaks are")
                 : fmt::format("every {} time steps (the history's cadence; the probe peaks see "
                               "every step, so at a probe an envelope can be slightly smaller)",
                               every),
      edges.size() > 2 ? " Dotted lines: span boundaries, labelled with the spans they separate."
                       : "");

  // Groups of cases drawn together: each scheme with the baseline in grey behind it; all
  // cases in one panel when the results are not a study.
  struct Group {
    std::string title;
    std::vector<std::string> cases;
  };
  std::vector<Group> groups;
  if (r.is_study() && !r.schemes.empty()) {
    for (const auto& s : r.schemes) groups.push_back({s.label, s.cases});
  } else {
    Group g{"all cases", {}};
    for (const auto& c : r.cases) g.cases.push_back(c.name);
    groups.push_back(g);
  }

  struct Panel {
    const char* key;
    const char* axis;
    double scale;
    const char* name;
  };
  const Panel quantities[] = {
      {"deflection", "most negative deflection (mm)", 1000.0, "Deflection envelope"},
      {"acceleration", "largest |a| (m/s\u00b2)", 1.0, "Acceleration envelope"}};
  for (const auto& q : quantities) {
    const bool defl = std::string(q.key) == "deflection";
    std::vector<std::string> panels;
    for (const auto& g : groups) {
      LinePlot plot;
      plot.x_label = "x along the deck (m)";
      plot.y_label = q.axis;
      plot.include_zero_y = true;
      plot.width = groups.size() > 1 ? 440 : 880;
      plot.height = 230;
      plot.vmarkers = span_markers(edges);
      plot.title = fmt::format("{}: {}{}", q.name, g.title,
                               r.is_study() ? " against the baseline (grey)" : "");
      std::vector<std::string> names;
      if (r.is_study()) names.push_back(r.baseline);
      for (const auto& n : g.cases)
        if (n != r.baseline || !r.is_study()) names.push_back(n);
      for (const auto& n : names) {
        auto it = env.find(n);
        if (it == env.end()) continue;
        LineSeries s;
        s.label = case_label(r, n);
        s.x = it->second.x;
        for (double v : defl ? it->second.w_min : it->second.a_max) s.y.push_back(v * q.scale);
        s.colour = r.colour_of(n);
        const bool backdrop = r.is_study() && n == r.baseline;
        if (backdrop) s.stroke = kBackdrop;
        s.width = backdrop ? 1.1 : 1.3;
        s.peak = defl ? -1 : 1;
        plot.series.push_back(std::move(s));
      }
      if (!plot.series.empty()) panels.push_back(render_line_plot(plot));
    }
    if (panels.empty()) continue;
    std::string grid = panels.size() == 1 ? "<div class=\"panels one\">" : "<div class=\"panels\">";
    for (const auto& p : panels) grid += "<div class=\"panel\">" + p + "</div>";
    grid += "</div>";
    h += figure(
        fmt::format("fig-envelope-{}", q.key), grid,
        fmt::format("{} along the deck{}, each trace's extreme ringed with its value.", q.name,
                    r.is_study() ? ": each scheme's cases (colour) against the baseline "
                                   "(grey)"
                                 : ""),
        fmt::format(" data-figure=\"envelope-{}\"", q.key));
  }

  // Where the worst value of each envelope is, and how much a scheme lowers the deck-wide
  // worst value (not only the value at the probe).
  const auto base_env = env.find(base.name);
  std::optional<Extreme> bw, ba;
  if (base_env != env.end()) {
    bw = extreme(base_env->second.x, base_env->second.w_min);
    ba = extreme(base_env->second.x, base_env->second.a_max);
  }
  const double x_lo = edges.empty() ? -1e300 : edges.front() + kEndMargin_m;
  const double x_hi = edges.empty() ? 1e300 : edges.back() - kEndMargin_m;
  Table t({"Case", "Largest deflection (mm)", "at x (m)", "Largest uplift (mm)",
           "Largest |a| (m/s\u00b2)", "at x (m)",
           fmt::format("Largest |a| \u2265 {} m from the deck ends (m/s\u00b2)", num(kEndMargin_m)),
           "at x (m)", "Change of the deck-wide worst"},
          true);
  t.caption("Deck-wide extremes of the envelopes and where they occur");
  for (const auto& c : r.cases) {
    auto it = env.find(c.name);
    if (it == env.end()) continue;
    const auto& e = it->second;
    const Extreme w = extreme(e.x, e.w_min), a = extreme(e.x, e.a_max),
                  ai = extreme(e.x, e.a_max, x_lo, x_hi);
    double up = 0;
    for (double v : e.w_max)
      if (std::isfinite(v)) up = std::max(up, v);
    auto where = [&](double x) {
      const std::string s = span_of(edges, x);
      return fmt::format("{:.1f}", x) + (s.empty() ? "" : " (" + s + ")");
    };
    std::string change = "\u2013";
    if (r.is_study() && c.name != base.name && bw && ba && bw->value != 0 && ba->value != 0)
      change = fmt::format("deflection {}%, acceleration {}%",
                           signed1(100.0 * (std::abs(w.value) / std::abs(bw->value) - 1)),
                           signed1(100.0 * (a.value / ba->value - 1)));
    t.row({swatch(r.colour_of(c.name)) + esc(c.label), fmt::format("{:.3f}", w.value * 1000),
           where(w.x), fmt::format("{:.3f}", up * 1000), fmt::format("{:.3f}", a.value), where(a.x),
           fmt::format("{:.3f}", ai.value), where(ai.x), change},
          {false, true, false, true, true, false, true, false, false});
  }
  h += t.html();
  return h;
}

}  // namespace vbi::report
