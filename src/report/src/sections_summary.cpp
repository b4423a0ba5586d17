// The summary a stakeholder reads in a minute (first in the report, before the contents)
// and the comfort verdicts for the driver and for people on the deck.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis.h"
#include "html.h"
#include "media.h"
#include "sections.h"

namespace vbi::report {

namespace {

std::string scheme_order(const Results& r, const std::vector<RankEntry>& e) {
  std::string s;
  for (std::size_t i = 0; i < e.size(); ++i)
    s += (i ? ", " : "") + fmt::format("{}. {}", i + 1, esc(e[i].scheme->label));
  (void)r;
  return s;
}

/// The driver's worst comfort entry of a case (largest weighted RMS), or a view of nothing.
JsonView worst_driver(const Case& c) {
  JsonView d = c.json["comfort"]["driver"], worst;
  double best = -1;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (auto a = d.at(i)["weighted_rms_m_s2"].number(); a && *a > best) {
      best = *a;
      worst = d.at(i);
    }
  return worst;
}

std::string deck_verdict(const JsonView& deck) {
  auto peak = deck["peak_m_s2"].number();
  if (!peak) return {};
  const double limit = deck["en1990_limit_m_s2"].number().value_or(0.7);
  const bool ok = deck["en1990_ok"].boolean().value_or(*peak <= limit);
  return fmt::format("{} m/s\u00b2 peak: {} ({})", num(*peak),
                     ok ? "within EN 1990's 0.7 m/s\u00b2" : "above EN 1990's 0.7 m/s\u00b2",
                     esc(deck["setra_comfort"].text().empty()
                             ? std::string("Setra range ") + deck["setra_range"].text()
                             : "Setra: " + deck["setra_comfort"].text()));
}

}  // namespace

std::string section_summary(Results& r) {
  std::string h;
  const Case& base = r.reference_case();
  if (!r.sweep_point.empty())
    h += fmt::format(
        "<p>This summary, like every section but <a href=\"#sweep\">Responses against "
        "speed</a>, shows the sweep at one point, {}; that section shows every speed.</p>\n",
        esc(r.sweep_point));
  if (!r.is_study() || r.schemes.empty()) {
    // A single case: its peaks and its comfort, in one paragraph.
    std::string p =
        fmt::format("<p class=\"finding\">{} at <code>{}</code>: ", esc(base.label), esc(r.probe));
    for (std::size_t i = 0; i < std::size(kQuantities); ++i) {
      const auto& q = kQuantities[i];
      auto v = probe_value(base, r.probe, q.summary_key);
      p += fmt::format("{}{} {} {}", i ? ", " : "", q.name, v ? num(*v * q.scale) : "\u2013",
                       q.unit);
    }
    p += ".";
    if (JsonView d = worst_driver(base); d.exists())
      p += fmt::format(" Driver (ISO 2631-1): a<sub>w</sub> = {} m/s\u00b2, {}.",
                       num_opt(d["weighted_rms_m_s2"].number()), esc(d["reaction"].text()));
    return h + p + "</p>\n";
  }
  const auto vbi = rank_schemes(r);
  const auto paper = rank_schemes_by_paper(r);
  if (vbi.empty()) return "<p>No scheme has all three reductions, so there is no finding.</p>\n";
  const RankEntry& top = vbi.front();
  // 1. The best scheme and its reductions.
  h += "<p class=\"finding\">";
  h += fmt::format(
      "<strong>{} works best</strong>: its best case, {}, lowers the peak deflection at "
      "<code>{}</code> by {}, the acceleration by {} and the velocity by {}. ",
      esc(top.scheme->label), esc(case_label(r, top.best_case)), esc(r.probe),
      pct(top.best_reductions[0]), pct(top.best_reductions[1]), pct(top.best_reductions[2]));
  // 2. The ranking against the paper's.
  if (!paper.empty()) {
    bool same = paper.size() == vbi.size();
    for (std::size_t i = 0; same && i < vbi.size(); ++i) same = vbi[i].scheme == paper[i].scheme;
    h += same ? fmt::format("The paper ranks the schemes in the same order ({}). ",
                            scheme_order(r, vbi))
              : fmt::format("The paper's ranking differs: vbi {}; paper {}. ", scheme_order(r, vbi),
                            scheme_order(r, paper));
  }
  // 3. The magnitude gap and its computed reason.
  JsonView pcases = r.root["paper_reference"]["cases"];
  auto pv = pcases[base.name]["deflection_min_m"].number();
  auto vv = probe_value(base, r.probe, "deflection_min_m");
  if (pv && vv && *pv != 0) {
    h += fmt::format("In magnitude vbi's baseline deflects {} mm against the paper's {} mm ({}%)",
                     num(*vv * 1000), num(*pv * 1000),
                     signed1(100.0 * (std::abs(*vv) / std::abs(*pv) - 1.0)));
    JsonView tw = r.root["truck_weight_scaling"];
    if (!tw["explanation"].text().empty())
      h += ": " + esc(tw["explanation"].text());
    else if (r.root["paper_reference"]["explanations"].size() > 0) {
      // The writer's first explanation states the computed reason (vehicle weight, DAF).
      std::string why = r.root["paper_reference"]["explanations"].at(0).text();
      const auto cut = why.find(". ");
      h += ": " + esc(cut == std::string::npos ? why : why.substr(cut + 2));
    }
    if (h.back() != '.') h += ".";
  }
  h += "</p>\n";

  // Headline table: per scheme, its best case, what it adds, the reductions against the
  // paper's, and the comfort verdicts.
  bool comfort = false;
  for (const auto& c : r.cases) comfort = comfort || c.json["comfort"].exists();
  // The reductions come right after the scheme, so that they are on the first screen of a
  // phone (the table scrolls sideways below 600 px).
  std::vector<std::string> head{"Scheme",   "Deflection", "Accel\u00aderation",
                                "Velocity", "Best case",  "What it adds"};
  if (comfort) head.push_back("Comfort: driver (ISO 2631-1); deck (EN 1990)");
  Table t(head);
  t.caption(
      fmt::format("Reductions of the peaks at <code>{}</code> against the baseline: vbi (paper in "
                  "brackets)",
                  esc(r.probe)));
  for (const auto& e : vbi) {
    const Case* c = r.find_case(e.best_case);
    const ModelChange mc = model_change(base, *c);
    std::vector<std::string> cells{esc(e.scheme->label)};
    for (std::size_t k = 0; k < std::size(kQuantities); ++k) {
      auto p = paper_reduction(r, c->name, kQuantities[k]);
      cells.push_back(pct(e.best_reductions[k]) +
                      (p ? fmt::format(" <span class=\"delta\">({})</span>", pct(*p)) : ""));
    }
    cells.push_back(swatch(r.colour_of(c->name)) + esc(c->label));
    std::string adds;
    if (mc.added_mass_kg)
      adds = fmt::format("{} t ({}%) mass", signed1(*mc.added_mass_kg / 1000),
                         signed1(100.0 * (mc.mass_ratio.value_or(1) - 1)));
    if (!mc.stiffness_html.empty()) adds += (adds.empty() ? "" : "; ") + mc.stiffness_html;
    cells.push_back(adds);
    if (comfort) {
      JsonView d = worst_driver(*c);
      const std::string deck = deck_verdict(c->json["comfort"]["deck"][r.probe]);
      cells.push_back((d.exists() ? fmt::format("a<sub>w</sub> {} m/s², {}",
                                                num_opt(d["weighted_rms_m_s2"].number()),
                                                esc(d["reaction"].text()))
                                  : std::string("–")) +
                      "; " + (deck.empty() ? std::string("–") : deck));
    }
    t.row(cells, {false, true, true, true, false, false, false});
  }
  h += t.html();
  {
    JsonView d = worst_driver(base);
    const std::string deck = deck_verdict(base.json["comfort"]["deck"][r.probe]);
    if (d.exists() || !deck.empty())
      h += fmt::format(
          "<p>Baseline ({}): driver {}; deck {}. Details in <a href=\"#comfort\">"
          "Comfort</a>; the paper comparison in <a href=\"#paper-comparison\">Against "
          "the paper</a>.</p>\n",
          esc(base.label),
          d.exists()
              ? fmt::format("a<sub>w</sub> = {} m/s\u00b2, {}",
                            num_opt(d["weighted_rms_m_s2"].number()), esc(d["reaction"].text()))
              : std::string("not computed"),
          deck.empty() ? std::string("not computed") : deck);
  }
  // One still and the side-by-side video.
  std::string media;
  const Case* best = r.find_case(top.best_case);
  if (best && !best->json["stills"].strings().empty())
    media += still_figure(r, *best, 0, "summary-still");
  else if (!base.json["stills"].strings().empty())
    media += still_figure(r, base, 0, "summary-still");
  media += side_by_side_figure(r, "summary-animation");
  if (!media.empty()) h += "<div class=\"summary-media\">" + media + "</div>\n";
  return h;
}

std::string section_comfort(Results& r) {
  std::string h;
  bool any = false;
  for (const auto& c : r.cases) any = any || c.json["comfort"].exists();
  if (r.root["paper_reference"].exists())
    h += "<p>The paper's reason for the study is discomfort: the deck vibrates enough to make "
         "drivers and pedestrians uncomfortable.</p>\n";
  h += "<p>Two audiences: the "
       "<strong>driver</strong>, judged by ISO 2631-1:1997 (whole-body vibration): the vertical "
       "body acceleration weighted with W<sub>k</sub> (Annex A), its RMS a<sub>w</sub>, the "
       "maximum 1 s running RMS (MTVV) and the vibration dose value VDV, with a<sub>w</sub> "
       "read against the comfort reactions of Annex C.2.3; and <strong>people on the "
       "deck</strong>, judged by the peak vertical acceleration at the probes against EN "
       "1990:2002 Annex A2, A2.4.3.2 (0.7 m/s\u00b2 for vertical vibration of footbridges) and "
       "the Setra (2006) footbridge comfort ranges (maximum &lt; 0.5, mean 0.5\u20131, minimum "
       "1\u20132.5 m/s\u00b2, unacceptable above).</p>\n"
       "<p>Assumptions: the seat is at the body's centre of mass (the histories hold the "
       "vertical acceleration there; pitch and roll at the seat are not added), the exposure is "
       "the whole recorded run, and W<sub>d</sub> (horizontal axes) is not applied because the "
       "vehicle models have no horizontal degrees of freedom.</p>\n";
  if (!any)
    return h +
           "<p class=\"missing\">summary.json carries no comfort values (written by an "
           "older vbi); rerun the study to compute them.</p>\n";
  Table d({"Case", "Vehicle", "a<sub>w</sub> (m/s\u00b2)", "MTVV (m/s\u00b2)",
           "VDV (m/s<sup>1.75</sup>)", "Crest factor", "Duration (s)", "ISO 2631-1 reaction"},
          true);
  d.caption("Driver: W<sub>k</sub>-weighted vertical acceleration of the vehicle body");
  Table k({"Case", "Probe", "Peak |a| (m/s\u00b2)", "Largest 1 s RMS (m/s\u00b2)",
           "EN 1990 (0.7 m/s\u00b2)", "Setra comfort"},
          true);
  k.caption("People on the deck: vertical acceleration at the probes");
  const Case& base = r.reference_case();
  JsonView base_driver = worst_driver(base);
  std::string verdicts;
  for (const auto& c : r.cases) {
    JsonView dr = c.json["comfort"]["driver"];
    for (std::size_t i = 0; i < dr.size(); ++i) {
      JsonView e = dr.at(i);
      d.row({swatch(r.colour_of(c.name)) + esc(c.label), esc(e["vehicle"].text()),
             num_opt(e["weighted_rms_m_s2"].number()), num_opt(e["mtvv_m_s2"].number()),
             num_opt(e["vdv_m_s1_75"].number()), num_opt(e["crest_factor"].number()),
             num_opt(e["duration_s"].number()), esc(e["reaction"].text())},
            {false, false, true, true, true, true, true, false});
    }
    JsonView deck = c.json["comfort"]["deck"];
    for (const auto& p : deck.keys()) {
      JsonView e = deck[p];
      auto peak = e["peak_m_s2"].number();
      const bool ok = e["en1990_ok"].boolean().value_or(peak && *peak <= 0.7);
      k.row({swatch(r.colour_of(c.name)) + esc(c.label), code(p), num_opt(peak),
             num_opt(e["rms_1s_max_m_s2"].number()), ok ? "within" : "<strong>exceeded</strong>",
             fmt::format("range {}: {}", esc(e["setra_range"].text()),
                         esc(e["setra_comfort"].text()))},
            {false, false, true, true, false, false});
    }
    // One verdict per case, with the numbers.
    JsonView w = worst_driver(c);
    JsonView dk = deck[r.probe];
    if (w.exists() || dk.exists()) {
      std::string v =
          fmt::format("<li>{}<strong>{}</strong>: ", swatch(r.colour_of(c.name)), esc(c.label));
      if (w.exists()) {
        v += fmt::format("driver a<sub>w</sub> {} m/s\u00b2 ({})",
                         num_opt(w["weighted_rms_m_s2"].number()), esc(w["reaction"].text()));
        auto a = w["weighted_rms_m_s2"].number(), a0 = base_driver["weighted_rms_m_s2"].number();
        if (&c != &base && a && a0 && *a0 > 0)
          v += fmt::format(", {}% against the baseline", signed1(100.0 * (*a / *a0 - 1)));
      }
      if (dk.exists()) v += (w.exists() ? "; deck " : "deck ") + deck_verdict(dk);
      verdicts += v + ".</li>\n";
    }
  }
  if (!verdicts.empty()) h += "<h3>Verdicts</h3>\n<ul class=\"verdicts\">\n" + verdicts + "</ul>\n";
  if (d.rows() > 0) h += "<h3>Driver</h3>\n" + d.html();
  if (k.rows() > 0) h += "<h3>People on the deck</h3>\n" + k.html();
  return h;
}

}  // namespace vbi::report
