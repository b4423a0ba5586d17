// Sections on what was modelled: the overview, the bridge model and what each case
// changes, the vehicle, the road and the modal frequencies.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <optional>

#include "html.h"
#include "sections.h"
#include "vbi/report/svg_plot.h"
#include "vbi/road/profile.h"

namespace vbi::report {

namespace fs = std::filesystem;

std::string section_overview(Results& r) {
  std::string h;
  h += "<table class=\"facts\">";
  auto fact = [&](const char* k, const std::string& v) {
    if (!v.empty()) h += fmt::format("<tr><th>{}</th><td>{}</td></tr>", k, esc(v));
  };
  fact("Scene", r.root["scene"].text());
  fact("vbi version", r.root["vbi_version"].text());
  fact("Cases", fmt::format("{}", r.cases.size()));
  if (r.is_study()) fact("Baseline (reductions refer to it)", case_label(r, r.baseline));
  if (r.is_study()) fact("Compared at probe", r.probe);
  h += "</table>\n";

  bool described = false;
  for (const auto& c : r.cases) described = described || !c.json["description"].text().empty();
  std::vector<std::string> head{"Case", "Label"};
  if (described) head.push_back("Description");
  Table t(head);
  t.caption("The cases of the results folder, in the order of every chart");
  for (const auto& c : r.cases) {
    std::vector<std::string> row{
        swatch(r.colour_of(c.name)) + code(c.name),
        esc(c.label) + (c.name == r.baseline ? " <em>(baseline)</em>" : "")};
    if (described) row.push_back(esc(c.json["description"].text()));
    t.row(row);
  }
  h += t.html();
  auto assumptions = r.root["assumptions"].strings();
  if (!assumptions.empty()) {
    h += "<h3>Study assumptions</h3><ul>";
    for (const auto& a : assumptions) h += "<li>" + esc(a) + "</li>";
    h += "</ul>\n";
  }
  return h;
}

std::string section_model(Results& r) {
  const Case& base = r.is_study() ? *r.find_case(r.baseline) : r.cases.front();
  JsonView m = base.json["model"];
  if (!m.exists()) return "<p>The results carry no model description.</p>\n";
  std::string h;
  if (r.is_study()) h += fmt::format("<p>Model of the baseline case, {}.</p>\n", esc(base.label));
  h += "<table class=\"facts\">";
  auto fact = [&](const char* k, const std::string& v) {
    if (!v.empty()) h += fmt::format("<tr><th>{}</th><td>{}</td></tr>", k, v);
  };
  fact("Kind", esc(m["kind"].text()));
  fact("Nodes", esc(m["nodes"].text()));
  fact("Elements", esc(m["elements"].text()));
  fact("Degrees of freedom", esc(m["dofs"].text()));
  if (auto mass = m["total_mass_kg"].number())
    fact("Total mass", fmt::format("{} t", num(*mass / 1000.0)));
  h += "</table>\n";
  if (m["figures"].size() > 0) {
    h += "<h3>Geometry and key figures</h3>\n";
    Table t({"Figure", "Value", "Unit"});
    t.caption("Geometry and key figures of the baseline model");
    for (std::size_t i = 0; i < m["figures"].size(); ++i) {
      JsonView f = m["figures"].at(i);
      // A figure may be a number or a phrase ("127 + 148 + 127").
      const bool is_num = f["value"].is_number();
      t.row({esc(f["name"].text()), is_num ? num(*f["value"].number()) : esc(f["value"].text()),
             esc(f["unit"].text())},
            {false, true, false});
    }
    h += t.html();
  }
  static constexpr const char* kProps[] = {"EA_N", "EIy_N_m2", "EIz_N_m2", "GJ_N_m2",
                                           "mass_per_length_kg_m"};
  if (m["sections"].size() > 0) {
    h += "<h3>Sections</h3>\n";
    Table t({"Section", "Group", "EA (N)", "EI<sub>y</sub> (N m\u00b2)",
             "EI<sub>z</sub> (N m\u00b2)", "GJ (N m\u00b2)", "m (kg/m)"},
            true);
    t.caption("Section properties of the baseline model");
    for (std::size_t i = 0; i < m["sections"].size(); ++i) {
      JsonView s = m["sections"].at(i);
      std::vector<std::string> cells{esc(s["name"].text()), esc(s["group"].text())};
      for (const char* p : kProps) cells.push_back(num_opt(s[p].number()));
      t.row(cells, {false, false, true, true, true, true, true});
    }
    h += t.html();
  }
  // What each other case changes: total mass and every section property that differs.
  if (r.is_study()) {
    Table t({"Case", "Item", "Baseline", "Case", "Ratio"});
    t.caption("What each case changes against the baseline model");
    int rows = 0;
    for (const auto& c : r.cases) {
      if (c.name == base.name) continue;
      JsonView cm = c.json["model"];
      auto m0 = m["total_mass_kg"].number(), m1 = cm["total_mass_kg"].number();
      if (m0 && m1 && *m0 != *m1) {
        t.row({esc(c.label), "total mass (t)", num(*m0 / 1000), num(*m1 / 1000), num(*m1 / *m0)},
              {false, false, true, true, true});
        ++rows;
      }
      // One row per section group and property, so that a deck of twenty slab strips
      // that all thicken reads as one change, with the range of values and ratios.
      struct Change {
        double a_min = 0, a_max = 0, b_min = 0, b_max = 0, r_min = 0, r_max = 0;
        int sections = 0;
      };
      std::vector<std::pair<std::string, Change>> changes;  // key "group property", in order
      std::vector<std::pair<std::string, std::vector<std::string>>> added;  // group, names
      auto entry = [](auto& list, const std::string& key) -> auto& {
        for (auto& e : list)
          if (e.first == key) return e.second;
        list.push_back({key, {}});
        return list.back().second;
      };
      for (std::size_t i = 0; i < cm["sections"].size(); ++i) {
        JsonView s = cm["sections"].at(i);
        const std::string sname = s["name"].text();
        const std::string group = s["group"].text().empty() ? sname : s["group"].text();
        JsonView s0;
        for (std::size_t k = 0; k < m["sections"].size(); ++k)
          if (m["sections"].at(k)["name"].text() == sname) s0 = m["sections"].at(k);
        if (!s0.exists()) {
          entry(added, group).push_back(sname);
          continue;
        }
        for (const char* p : kProps) {
          auto a = s0[p].number(), b = s[p].number();
          if (!a || !b || std::abs(*a - *b) <= 1e-9 * std::max(std::abs(*a), std::abs(*b)))
            continue;
          Change& ch = entry(changes, group + " " + p);
          const double r = *a != 0 ? *b / *a : 0.0;
          if (ch.sections == 0) {
            ch = {*a, *a, *b, *b, r, r, 0};
          } else {
            ch.a_min = std::min(ch.a_min, *a), ch.a_max = std::max(ch.a_max, *a);
            ch.b_min = std::min(ch.b_min, *b), ch.b_max = std::max(ch.b_max, *b);
            ch.r_min = std::min(ch.r_min, r), ch.r_max = std::max(ch.r_max, r);
          }
          ++ch.sections;
        }
      }
      auto range = [](double lo, double hi) {
        return std::abs(hi - lo) <= 1e-6 * std::max(std::abs(lo), std::abs(hi))
                   ? num(lo)
                   : num(lo) + " \u2013 " + num(hi);
      };
      for (const auto& [group, names] : added) {
        const std::string which =
            names.size() == 1 ? names.front() : names.front() + " \u2026 " + names.back();
        t.row({esc(c.label),
               which == group ? esc(which) : fmt::format("{} ({})", esc(which), esc(group)),
               "(absent)",
               fmt::format("{} section{} added", names.size(), names.size() == 1 ? "" : "s"), ""});
        ++rows;
      }
      for (const auto& [key, ch] : changes) {
        t.row({esc(c.label),
               esc(key) + (ch.sections > 1 ? fmt::format(" ({} sections)", ch.sections) : ""),
               range(ch.a_min, ch.a_max), range(ch.b_min, ch.b_max), range(ch.r_min, ch.r_max)},
              {false, false, true, true, true});
        ++rows;
      }
    }
    if (rows > 0) {
      h += "<h3>What the other cases change</h3>\n";
      h += t.html();
    }
  }
  // Assumptions common to every case are listed plainly; one that only some cases make
  // (a variant's own deck, say) is labelled with those cases.
  std::vector<std::pair<std::string, std::vector<std::string>>> assumptions;  // text, cases
  for (const auto& c : r.cases)
    for (const auto& a : c.json["model"]["assumptions"].strings()) {
      auto it = std::find_if(assumptions.begin(), assumptions.end(),
                             [&](const auto& x) { return x.first == a; });
      if (it == assumptions.end()) {
        assumptions.push_back({a, {}});
        it = std::prev(assumptions.end());
      }
      it->second.push_back(c.label);
    }
  if (!assumptions.empty()) {
    h += "<h3>Modelling assumptions</h3><ul>";
    for (const auto& [a, cases] : assumptions) {
      std::string who;
      if (cases.size() < r.cases.size())
        for (std::size_t i = 0; i < cases.size(); ++i) who += (i ? ", " : "") + esc(cases[i]);
      h += "<li>" + (who.empty() ? std::string() : "<strong>" + who + ":</strong> ") + esc(a) +
           "</li>";
    }
    h += "</ul>\n";
  }
  // The time integration is part of the model a reader must know to trust the numbers.
  Table t({"Case", "Representation", "\u0394t (s)", "Steps", "\u03b2", "\u03b3", "Modes"});
  t.caption("Time integration of each case");
  int rows = 0;
  for (const auto& c : r.cases) {
    JsonView in = c.json["integration"];
    if (!in.exists()) continue;
    t.row({esc(c.label), esc(in["representation"].text()), num_opt(in["dt_s"].number()),
           esc(in["steps"].text()), num_opt(in["beta"].number()), num_opt(in["gamma"].number()),
           esc(in["modes"].text())},
          {false, false, true, true, true, true, true});
    ++rows;
  }
  if (rows > 0) {
    h += "<h3>Time integration (Newmark)</h3>\n";
    h += t.html();
  }
  return h;
}

std::string section_vehicle(Results& r) {
  const Case& base = r.is_study() ? *r.find_case(r.baseline) : r.cases.front();
  JsonView v = base.json["vehicles"];
  if (v.size() == 0) return "<p>The results list no vehicles.</p>\n";
  Table t({"Vehicle", "Preset", "Mass (t)", "DOFs", "Speed (m/s)", "Speed (km/h)"});
  t.caption("Vehicles");
  for (std::size_t i = 0; i < v.size(); ++i) {
    JsonView e = v.at(i);
    auto mass = e["mass_kg"].number();
    auto speed = e["speed_m_s"].number();
    t.row({esc(e["name"].text()), esc(e["preset"].text()), mass ? num(*mass / 1000) : std::string(),
           esc(e["dof_count"].text()), num_opt(speed), speed ? num(*speed * 3.6) : std::string()},
          {false, false, true, true, true, true});
  }
  return t.html();
}

namespace {

/// ISO 8608 class bounds G_d(n0) in m^3 (lower, geometric mean, upper): as the writer
/// recorded them ("class_gd_n0_m3"), else from the road module's table of ISO 8608 Table 1.
std::optional<std::array<double, 3>> class_bounds(const JsonView& road) {
  auto b = road["class_gd_n0_m3"].numbers();
  if (b.size() == 3) return std::array<double, 3>{b[0], b[1], b[2]};
  const std::string cls = road["class"].text();
  if (cls.size() != 1 || !std::isalpha(static_cast<unsigned char>(cls[0]))) return std::nullopt;
  const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(cls[0])));
  if (c < 'A' || c > 'H') return std::nullopt;
  return std::array<double, 3>{road::iso8608_gd_n0(c, road::Level::kLower),
                               road::iso8608_gd_n0(c, road::Level::kGeometricMean),
                               road::iso8608_gd_n0(c, road::Level::kUpper)};
}

}  // namespace

std::string section_road(Results& r) {
  std::string h;
  Table t({"Case", "Class", "Level", "G<sub>d</sub>(n<sub>0</sub>) (m\u00b3)",
           "n<sub>1</sub> (1/m)", "n<sub>2</sub> (1/m)", "Harmonics", "Seed", "Amplitude"},
          true);
  t.caption("Road roughness of each case");
  int rows = 0;
  for (const auto& c : r.cases) {
    JsonView road = c.json["road"];
    if (!road.exists()) continue;
    const std::string conv = road["convention"].text();
    t.row({esc(c.label), esc(road["class"].text()), esc(road["level"].text()),
           num_opt(road["gd_n0_m3"].number()), num_opt(road["n1_per_m"].number()),
           num_opt(road["n2_per_m"].number()), esc(road["harmonics"].text()),
           esc(road["seed"].text()),
           conv == "paper" ? "a<sub>k</sub>\u00b2 = 4 G<sub>d</sub> \u0394n (paper, Eq. 41)"
           : conv == "iso" ? "a<sub>k</sub>\u00b2 = 2 G<sub>d</sub> \u0394n (ISO 8608)"
                           : esc(conv)},
          {false, false, false, true, true, true, true, true, false});
    ++rows;
  }
  if (rows == 0) return "<p>The results carry no road description (smooth road).</p>\n";
  h += t.html();

  const Case& base = r.is_study() ? *r.find_case(r.baseline) : r.cases.front();
  JsonView road = base.json["road"];
  if (auto rel = road["profile_csv"].string()) {
    if (auto p = r.inside(*rel, "road.profile_csv")) {
      if (!fs::exists(*p)) {
        r.note(fmt::format("{} is missing: no road profile plot", *rel));
      } else {
        CsvTable prof = read_csv(*p);
        const auto* x = prof.column("station_m");
        LinePlot plot;
        plot.x_label = "station x (m)";
        plot.y_label = "elevation r (mm)";
        plot.height = 260;
        plot.title = "Road profile under the two wheel tracks";
        int k = 0;
        double sum2 = 0;
        std::size_t count = 0;
        for (const char* track : {"left_m", "right_m"}) {
          const auto* y = prof.column(track);
          if (!x || !y) continue;
          LineSeries s;
          s.label = std::string(track) == "left_m" ? "left wheel track" : "right wheel track";
          s.x = *x;
          for (double v : *y) {
            s.y.push_back(v * 1000);
            if (std::isfinite(v) && k == 0) {
              sum2 += v * v;
              ++count;
            }
          }
          s.colour = k == 0 ? 1 : 2;
          s.dash = k;
          s.width = 1.0;
          plot.series.push_back(std::move(s));
          ++k;
        }
        if (plot.series.empty()) {
          r.note(fmt::format("{} has no station_m/left_m/right_m columns", *rel));
        } else {
          std::string caption = fmt::format("Road profile of {} ({})", esc(base.label), esc(*rel));
          auto g0 = road["gd_n0_m3"].number(), n1 = road["n1_per_m"].number(),
               n2 = road["n2_per_m"].number();
          // Summaries written before "waviness" was recorded used ISO 8608's w = 2.
          const double w = road["waviness"].number().value_or(2.0);
          if (count > 0 && g0 && n1 && n2 && *n1 > 0 && *n2 > *n1) {
            // Variance of the one-sided PSD G_d(n0) (n/n0)^-w over [n1, n2] (ISO 8608, n0 =
            // 0.1 /m): G_d(n0) n0^w (n2^(1-w) - n1^(1-w)) / (1 - w), or G_d(n0) n0 ln(n2/n1)
            // for w = 1; doubled by the paper's amplitude (Eq. 41).
            const double n0 = 0.1;
            double var = std::abs(w - 1) < 1e-9
                             ? *g0 * n0 * std::log(*n2 / *n1)
                             : *g0 * std::pow(n0, w) *
                                   (std::pow(*n2, 1 - w) - std::pow(*n1, 1 - w)) / (1 - w);
            if (road["convention"].text() == "paper") var *= 2;
            caption += fmt::format(
                ". RMS of the left track {} mm; the PSD it was generated from (waviness w = {}) "
                "implies {} mm",
                num(std::sqrt(sum2 / static_cast<double>(count)) * 1000), num(w),
                num(std::sqrt(var) * 1000));
          }
          h += figure("fig-road-profile", render_line_plot(plot), caption + ".");
        }
      }
    }
  }
  if (auto rel = road["psd_csv"].string()) {
    if (auto p = r.inside(*rel, "road.psd_csv")) {
      if (!fs::exists(*p)) {
        r.note(fmt::format("{} is missing: no road PSD plot", *rel));
      } else {
        CsvTable psd = read_csv(*p);
        const auto* n = psd.column("n_per_m");
        LinePlot plot;
        plot.x_label = "spatial frequency n (cycles/m)";
        plot.y_label = "displacement PSD (m\u00b3)";
        plot.log_x = plot.log_y = true;
        plot.height = 340;
        plot.title = "Displacement PSD of the road against the ISO 8608 class";
        if (n && psd.column("periodogram_m3"))
          plot.series.push_back(
              {"periodogram of the profile", *n, *psd.column("periodogram_m3"), 6, 0, 1.0, {}});
        if (n && psd.column("target_m3"))
          plot.series.push_back({"target PSD", *n, *psd.column("target_m3"), 0, 0, 2.0, {}});
        const std::string cls = road["class"].text();
        if (auto band = class_bounds(road); band && n && !n->empty()) {
          double lo = 1e300, hi = 0;
          for (double v : *n)
            if (v > 0 && std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
          const char* names[] = {"lower bound", "geometric mean", "upper bound"};
          for (int i = 0; i < 3; ++i) {
            LineSeries s;
            s.label = fmt::format("class {} {}", cls, names[i]);
            for (int k = 0; k <= 40 && hi > lo; ++k) {
              const double nn = lo * std::pow(hi / lo, k / 40.0);
              s.x.push_back(nn);
              s.y.push_back((*band)[static_cast<std::size_t>(i)] * std::pow(nn / 0.1, -2.0));
            }
            s.colour = i == 1 ? 2 : 3;
            s.dash = i == 1 ? 1 : 2;
            s.width = 1.6;
            plot.series.push_back(std::move(s));
          }
        }
        if (plot.series.empty()) {
          r.note(fmt::format("{} has no n_per_m/periodogram_m3/target_m3 columns", *rel));
        } else {
          std::string caption = fmt::format(
              "Displacement PSD of the road of {} on log-log axes: the target "
              "G<sub>d</sub>(n<sub>0</sub>)(n/0.1)<sup>−w</sup> with w = {}{}, against the "
              "ISO 8608 class band (the standard defines the classes with w = 2)",
              esc(base.label), num(road["waviness"].number().value_or(2.0)),
              road["waviness"].exists() ? ""
                                        : " (not recorded in summary.json; ISO's value assumed)");
          if (road["convention"].text() == "paper")
            caption +=
                "; with the paper's amplitude the periodogram sits a factor 2 above "
                "the target";
          h += figure("fig-road-psd", render_line_plot(plot), caption + ".");
        }
      }
    }
  }
  return h;
}

std::string section_modal(Results& r) {
  std::size_t modes = 0;
  for (const auto& c : r.cases) modes = std::max(modes, c.json["modal"]["frequencies_hz"].size());
  if (modes == 0) return "<p>The results carry no modal frequencies.</p>\n";
  modes = std::min<std::size_t>(modes, 30);
  const Case* base = r.is_study() ? r.find_case(r.baseline) : nullptr;
  std::vector<std::string> head{"Mode"};
  const Case& first = base ? *base : r.cases.front();
  head.push_back(esc(first.label) + " (Hz)");
  const bool has_dir = first.json["modal"]["dominant_direction"].size() > 0;
  if (has_dir) head.push_back("Dominant direction");
  for (const auto& c : r.cases)
    if (&c != &first) head.push_back(esc(c.label) + (base ? " (Hz, change)" : " (Hz)"));
  Table t(head, true);
  t.caption("Natural frequencies by mode number");
  auto f0 = first.json["modal"]["frequencies_hz"].numbers();
  auto dirs = first.json["modal"]["dominant_direction"].strings();
  for (std::size_t i = 0; i < modes; ++i) {
    std::vector<std::string> row{fmt::format("{}", i + 1)};
    std::vector<bool> numeric{true, true};
    row.push_back(i < f0.size() ? fmt::format("{:.4f}", f0[i]) : "");
    if (has_dir) {
      row.push_back(i < dirs.size() ? esc(dirs[i]) : "");
      numeric.push_back(false);
    }
    for (const auto& c : r.cases) {
      if (&c == &first) continue;
      auto f = c.json["modal"]["frequencies_hz"].numbers();
      std::string cell;
      if (i < f.size()) {
        cell = fmt::format("{:.4f}", f[i]);
        if (base && i < f0.size() && f0[i] > 0)
          cell += " <span class=\"delta\">(" + signed1(100.0 * (f[i] / f0[i] - 1.0)) + "%)</span>";
      }
      row.push_back(cell);
      numeric.push_back(true);
    }
    t.row(row, numeric);
  }
  std::string h;
  if (base)
    h += "<p>Frequencies are listed by mode number (ascending order in each case); the change "
         "is against the same mode number of the baseline, so a reordering of modes shows as a "
         "large change.</p>\n";
  h += t.html();
  std::vector<std::string> used;
  for (const auto& c : r.cases)
    if (auto u = c.json["modal"]["modes_used"].number())
      used.push_back(fmt::format("{}: {:.0f}", esc(c.label), *u));
  if (!used.empty()) {
    h += "<p>Modes retained in the modal time integration: ";
    for (std::size_t i = 0; i < used.size(); ++i) h += (i ? ", " : "") + used[i];
    h += ".</p>\n";
  }
  return h;
}

}  // namespace vbi::report

namespace vbi::report {

namespace {

struct DeckShapes {
  std::vector<double> x;
  std::vector<std::vector<double>> modes;  // modes[k][i]
};

std::optional<DeckShapes> deck_shapes(Results& r, const Case& c) {
  auto rel = c.json["modal"]["deck_shapes_csv"].string();
  if (!rel) return std::nullopt;
  auto p = r.inside(*rel, "modal.deck_shapes_csv");
  if (!p) return std::nullopt;
  if (!fs::exists(*p)) {
    r.note(fmt::format("{} is missing: no mode shapes for case '{}'", *rel, c.name));
    return std::nullopt;
  }
  CsvTable t = read_csv(*p);
  const auto* x = t.column("x_m");
  if (!x) return std::nullopt;
  DeckShapes s;
  s.x = *x;
  for (int k = 1;; ++k) {
    const auto* m = t.column(fmt::format("mode_{}", k));
    if (!m) break;
    s.modes.push_back(*m);
  }
  return s;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) s += a[i] * b[i];
  return s;
}

/// Modal assurance criterion of two sampled shapes (Allemang & Brown 1982):
/// (a.b)^2 / ((a.a)(b.b)), 1 for the same shape up to scale.
double mac(const std::vector<double>& a, const std::vector<double>& b) {
  const double aa = dot(a, a), bb = dot(b, b);
  return aa > 0 && bb > 0 ? dot(a, b) * dot(a, b) / (aa * bb) : 0.0;
}

}  // namespace

std::string section_mode_shapes(Results& r) {
  const Case& base = r.reference_case();
  auto b = deck_shapes(r, base);
  if (!b || b->modes.empty()) return {};
  const auto f0 = base.json["modal"]["frequencies_hz"].numbers();
  const auto dirs = base.json["modal"]["dominant_direction"].strings();
  // Pair each baseline mode with the mode of each case whose deck shape matches best.
  struct Pair {
    int mode = -1;
    double mac = 0;
  };
  std::vector<const Case*> others;
  std::vector<DeckShapes> shapes;
  for (const auto& c : r.cases) {
    if (&c == &base) continue;
    if (auto s = deck_shapes(r, c); s && !s->modes.empty()) {
      others.push_back(&c);
      shapes.push_back(std::move(*s));
    }
  }
  const std::size_t n = std::min<std::size_t>(b->modes.size(), 8);
  std::vector<std::vector<Pair>> pairs(n, std::vector<Pair>(others.size()));
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t c = 0; c < others.size(); ++c)
      for (std::size_t m = 0; m < shapes[c].modes.size(); ++m) {
        const double v = mac(b->modes[k], shapes[c].modes[m]);
        if (v > pairs[k][c].mac) pairs[k][c] = {static_cast<int>(m), v};
      }
  std::string h = fmt::format(
      "<p>Vertical deck shapes of the lowest modes of {} along the first vehicle's lane "
      "(y = {} m), each scaled to its largest amplitude. Modes of the other cases are paired "
      "with the baseline's by the modal assurance criterion of these deck shapes, MAC = "
      "(\u03c6<sub>a</sub>\u00b7\u03c6<sub>b</sub>)\u00b2 / "
      "((\u03c6<sub>a</sub>\u00b7\u03c6<sub>a</sub>)(\u03c6<sub>b</sub>\u00b7\u03c6<sub>b</sub>)) "
      "(Allemang &amp; Brown 1982); a MAC below 0.8 means the case has no clear counterpart. "
      "Lateral and torsional modes move the lane little, so their deck shapes are small.</p>\n",
      esc(base.label), num(base.json["modal"]["deck_shapes_y_m"].number().value_or(0)));
  if (!others.empty()) {
    std::vector<std::string> head{"Baseline mode", "f (Hz)"};
    for (const Case* c : others) head.push_back(swatch(r.colour_of(c->name)) + esc(c->label));
    Table t(head, true);
    t.caption("Paired modes: the case's mode number, frequency (change) and MAC");
    for (std::size_t k = 0; k < n; ++k) {
      std::vector<std::string> row{
          fmt::format("{}{}", k + 1, k < dirs.size() ? " (" + esc(dirs[k]) + ")" : std::string()),
          k < f0.size() ? fmt::format("{:.3f}", f0[k]) : ""};
      std::vector<bool> numeric{false, true};
      for (std::size_t c = 0; c < others.size(); ++c) {
        const Pair& p = pairs[k][c];
        const auto f = others[c]->json["modal"]["frequencies_hz"].numbers();
        std::string cell = p.mode < 0 ? std::string("\u2013")
                                      : fmt::format("{}: {:.3f} Hz", p.mode + 1,
                                                    static_cast<std::size_t>(p.mode) < f.size()
                                                        ? f[static_cast<std::size_t>(p.mode)]
                                                        : 0.0);
        if (p.mode >= 0 && k < f0.size() && static_cast<std::size_t>(p.mode) < f.size() &&
            f0[k] > 0)
          cell += fmt::format(" ({}%)",
                              signed1(100.0 * (f[static_cast<std::size_t>(p.mode)] / f0[k] - 1)));
        if (p.mode >= 0) cell += fmt::format(", MAC {:.2f}", p.mac);
        if (p.mode >= 0 && p.mac < 0.8) cell = "<span class=\"delta\">" + cell + "</span>";
        row.push_back(cell);
        numeric.push_back(false);
      }
      t.row(row, numeric);
    }
    h += t.html();
  }
  // The gallery: one panel per baseline mode, the baseline's shape and the paired shape of
  // each case (sign aligned), so a stiffening that changes the shape is visible.
  std::vector<std::string> panels;
  auto scaled = [](std::vector<double> v, double sign) {
    double m = 0;
    for (double x : v)
      if (std::isfinite(x)) m = std::max(m, std::abs(x));
    for (double& x : v) x = m > 0 ? sign * x / m : 0.0;
    return v;
  };
  for (std::size_t k = 0; k < n; ++k) {
    LinePlot plot;
    plot.x_label = "x (m)";
    plot.y_label = "vertical shape (scaled)";
    plot.width = 440;
    plot.height = 200;
    plot.title = fmt::format("Mode {} of {}{}", k + 1, base.label,
                             k < f0.size() ? fmt::format(", {:.3f} Hz", f0[k]) : std::string());
    plot.series.push_back({fmt::format("{} mode {}", base.label, k + 1),
                           b->x,
                           scaled(b->modes[k], 1.0),
                           0,
                           0,
                           1.6,
                           {},
                           0,
                           true});
    for (std::size_t c = 0; c < others.size(); ++c) {
      const Pair& p = pairs[k][c];
      if (p.mode < 0 || p.mac < 0.8) continue;
      const auto& m = shapes[c].modes[static_cast<std::size_t>(p.mode)];
      const double sign = dot(b->modes[k], m) < 0 ? -1.0 : 1.0;
      plot.series.push_back({fmt::format("{} mode {}", others[c]->label, p.mode + 1),
                             shapes[c].x,
                             scaled(m, sign),
                             r.colour_of(others[c]->name),
                             1,
                             1.1,
                             {},
                             0,
                             others.size() <= 3});
    }
    panels.push_back("<div class=\"panel\">" + render_line_plot(plot) + "</div>");
  }
  std::string grid = "<div class=\"panels\">";
  for (const auto& p : panels) grid += p;
  grid += "</div>";
  h += figure("fig-mode-shapes", grid,
              fmt::format("The lowest {} modes of {} (black) with the MAC-paired modes of the "
                          "other cases (dashed, in their colours; pairs with MAC \u2265 0.8).",
                          n, esc(base.label)),
              " data-figure=\"mode-shapes\"");
  return h;
}

}  // namespace vbi::report
