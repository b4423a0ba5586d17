// Sections on what the bridge and vehicles did: peak responses, the ranking of the
// schemes, time histories, acceleration spectra, Monte Carlo statistics, the paper.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis.h"
#include "html.h"
#include "sections.h"
#include "vbi/report/svg_plot.h"

namespace vbi::report {

namespace {

/// Grey of the baseline drawn behind each variant (the baseline's own colour is black).
constexpr const char* kBackdrop = "#9a9a9a";

std::string quantity_word(const Quantity& q) {
  return std::string(q.key) == "deflection" ? "most negative" : "peak magnitude";
}

/// A small panel: the baseline in grey behind one case, both with peak markers,
/// optionally zoomed, with span markers and the paper's peaks as reference lines.
std::string history_panel(Results& r, const std::string& case_name, const std::string& probe,
                          const Quantity& q, const Timeline& tl, bool zoom, int width) {
  LinePlot plot;
  plot.x_label = "time t (s)";
  plot.y_label = q.history_axis;
  plot.include_zero_y = std::string(q.key) == "deflection";
  plot.width = width;
  plot.height = 230;
  plot.vmarkers = tl.markers;
  if (zoom && tl.zoom_to_s > tl.zoom_from_s) {
    plot.x_min = tl.zoom_from_s;
    plot.x_max = tl.zoom_to_s;
  }
  const std::string column = probe + q.column;
  std::vector<std::string> names;
  if (r.is_study() && case_name != r.baseline) names.push_back(r.baseline);
  names.push_back(case_name);
  const int peak = std::string(q.key) == "deflection" ? -1 : 1;
  for (const auto& name : names) {
    const CsvTable* hist = r.history(name);
    if (!hist) continue;
    const auto* t = hist->column("t_s");
    const auto* y = hist->column(column);
    if (!t || !y) {
      r.note(fmt::format("histories/{}.csv has no column '{}'", name, column));
      continue;
    }
    LineSeries s;
    s.label = case_label(r, name);
    s.x = *t;
    s.y.reserve(y->size());
    for (double v : *y) s.y.push_back(v * q.scale);
    const bool backdrop = names.size() > 1 && name == r.baseline;
    s.colour = r.colour_of(name);
    if (backdrop) s.stroke = kBackdrop;
    s.width = backdrop ? 1.1 : 1.3;
    s.peak = peak;
    plot.series.push_back(std::move(s));
  }
  // The paper's peaks (its Tables 4-6) for the same cases, as dashed lines. Deflection
  // is signed; the other two are magnitudes, drawn on the side of the larger excursion.
  JsonView paper = r.root["paper_reference"]["cases"];
  for (const auto& name : names)
    if (auto p = paper[name][q.summary_key].number())
      plot.references.push_back(
          {*p * q.scale, fmt::format("paper, {}: {:.3g}", case_label(r, name), *p * q.scale),
           name == r.baseline && names.size() > 1 ? 0 : r.colour_of(name)});
  plot.title = fmt::format("{} at {}: {}{}", q.name, probe, case_label(r, case_name),
                           names.size() > 1 ? " against the baseline (grey)" : "");
  if (plot.series.empty()) return "<p class=\"missing\">No history data for this plot.</p>";
  return render_line_plot(plot);
}

/// A grid of panels (two columns on wide screens) in one figure.
std::string panel_grid(const std::vector<std::string>& panels) {
  std::string h = panels.size() == 1 ? "<div class=\"panels one\">" : "<div class=\"panels\">";
  for (const auto& p : panels) h += "<div class=\"panel\">" + p + "</div>";
  return h + "</div>";
}

}  // namespace

std::string section_ranking(Results& r) {
  const auto entries = rank_schemes(r);
  if (entries.empty())
    return "<p>No scheme has all three reductions at the compared probe, so no ranking is "
           "possible.</p>\n";
  std::string h = fmt::format(
      "<p>Each scheme is scored by its best case: the mean of the reductions of "
      "peak deflection, acceleration and velocity at <code>{}</code> against the "
      "baseline (positive = smaller response). The mean over all cases of a scheme "
      "is shown as well.</p>\n",
      esc(r.probe));
  Table t({"Rank", "Scheme", "Best case", "Deflection", "Accel\u00aderation", "Velocity",
           "Mean, best case", "Mean, all cases"});
  t.caption(fmt::format("Reductions (%) against the baseline at <code>{}</code>", esc(r.probe)));
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    t.row({fmt::format("{}", i + 1), esc(e.scheme->label),
           swatch(r.colour_of(e.best_case)) + esc(case_label(r, e.best_case)),
           pct(e.best_reductions[0]), pct(e.best_reductions[1]), pct(e.best_reductions[2]),
           "<strong>" + pct(e.best_mean) + "</strong>", pct(e.scheme_mean)},
          {true, false, false, true, true, true, true, true});
  }
  h += t.html();
  const auto& top = entries.front();
  h += "<p class=\"finding\">";
  h += fmt::format(
      "<strong>{}</strong> ranks first: its best case, {}, reduces deflection by {}, "
      "acceleration by {} and velocity by {} (mean {})",
      esc(top.scheme->label), esc(case_label(r, top.best_case)), pct(top.best_reductions[0]),
      pct(top.best_reductions[1]), pct(top.best_reductions[2]), pct(top.best_mean));
  if (entries.size() > 1) {
    const auto& second = entries[1];
    h += fmt::format(", {:.1f} percentage points more than the runner-up, {} (mean {} with {})",
                     top.best_mean - second.best_mean, esc(second.scheme->label),
                     pct(second.best_mean), esc(case_label(r, second.best_case)));
  }
  h += ".";
  // Whether the ranking survives road roughness: compare the gap with the seed spread.
  if (entries.size() > 1) {
    const Case* a = r.find_case(top.best_case);
    const Case* b = r.find_case(entries[1].best_case);
    auto sa = a->json["realisations"][r.probe]["deflection_min_m"]["std"].number();
    auto sb = b->json["realisations"][r.probe]["deflection_min_m"]["std"].number();
    auto ma = a->json["realisations"][r.probe]["deflection_min_m"]["mean"].number();
    auto mb = b->json["realisations"][r.probe]["deflection_min_m"]["mean"].number();
    if (sa && sb && ma && mb) {
      const double gap = std::abs(std::abs(*mb) - std::abs(*ma));
      const double spread = std::hypot(*sa, *sb);
      h += fmt::format(
          " Over the roughness realisations the mean peak deflections of these two cases "
          "differ by {} mm against a combined standard deviation of {} mm, so the order "
          "{}.",
          num(gap * 1000), num(spread * 1000),
          gap > 2 * spread ? "is robust to the road sample" : "may change with the road sample");
    }
  }
  h += "</p>\n";
  return h;
}

std::string section_maxima(Results& r) {
  Table t(
      {"Case", "Probe", "w<sub>min</sub> (mm)", "w<sub>max</sub> (mm)", "|v|<sub>max</sub> (mm/s)",
       "|a|<sub>max</sub> (m/s\u00b2)", "w<sub>static,min</sub> (mm)", "DAF"},
      true);
  t.caption("Peak responses of every case at every probe");
  for (const auto& c : r.cases) {
    for (const auto& p : c.json["probes"].keys()) {
      JsonView pr = c.json["probes"][p];
      auto mm = [&](const char* k) {
        auto v = pr[k].number();
        return v ? num(*v * 1000) : std::string();
      };
      t.row({swatch(r.colour_of(c.name)) + esc(c.label), code(p), mm("deflection_min_m"),
             mm("deflection_max_m"), mm("velocity_absmax_m_s"),
             num_opt(pr["acceleration_absmax_m_s2"].number()), mm("deflection_static_min_m"),
             num_opt(pr["daf"].number())},
            {false, false, true, true, true, true, true, true});
    }
  }
  return "<p>Peak responses of every case at every probe (upward positive; DAF = dynamic over "
         "quasi-static minimum deflection).</p>\n" +
         t.html();
}

std::string section_scheme(Results& r, const Scheme& s) {
  std::string h;
  // Table in the form of the paper's Tables 4-6: baseline, then each case and its effect.
  std::vector<std::string> head{"Response", esc(case_label(r, r.baseline))};
  std::vector<bool> numeric{false, true};
  for (const auto& c : s.cases) {
    head.push_back(esc(case_label(r, c)));
    head.push_back("Reduction");
    numeric.push_back(true);
    numeric.push_back(true);
  }
  Table t(head);
  t.caption(fmt::format("{}: peak responses at <code>{}</code>", esc(s.label), esc(r.probe)));
  const Case* base = r.find_case(r.baseline);
  for (const auto& q : kQuantities) {
    std::vector<std::string> row{fmt::format("{} ({})", q.name, q.unit)};
    auto v0 = probe_value(*base, r.probe, q.summary_key);
    row.push_back(v0 ? num(*v0 * q.scale) : "");
    for (const auto& cname : s.cases) {
      const Case* c = r.find_case(cname);
      auto v = probe_value(*c, r.probe, q.summary_key);
      row.push_back(v ? num(*v * q.scale) : "");
      auto red = case_reduction(r, *c, q);
      row.push_back(red ? pct(*red) : "");
    }
    t.row(row, numeric);
  }
  h += fmt::format(
      "<p>Peak responses at <code>{}</code> (deflection: most negative value; acceleration "
      "and velocity: largest magnitude) and their reduction against the baseline, "
      "100 (1 \u2212 |case| / |baseline|).</p>\n",
      esc(r.probe));
  h += t.html();
  // Small multiples: one panel per case of the scheme, the baseline in grey behind it,
  // zoomed on the crossing of the probe's span; peaks ringed, the paper's peaks dashed.
  const Timeline tl = timeline(r, *base);
  const std::string sid = slug(s.name);
  for (const auto& q : kQuantities) {
    std::vector<std::string> panels;
    for (const auto& c : s.cases) panels.push_back(history_panel(r, c, r.probe, q, tl, true, 440));
    std::string caption = fmt::format(
        "{} at <code>{}</code>, {}: each case of {} (colour) against the baseline (grey){}. "
        "Rings mark each trace's {} value in the window (the table gives the whole run's); "
        "dashed lines are the paper's peaks; dotted verticals mark where the truck's front "
        "axle enters each span.",
        q.name, esc(r.probe), tl.zoom_to_s > tl.zoom_from_s ? tl.zoom_text : "whole run",
        esc(s.label),
        tl.zoom_to_s > tl.zoom_from_s
            ? fmt::format(", t = {:.1f}\u2013{:.1f} s", tl.zoom_from_s, tl.zoom_to_s)
            : std::string(),
        quantity_word(q));
    h += figure(fmt::format("fig-{}-{}", sid, q.key), panel_grid(panels), caption,
                fmt::format(" data-scheme=\"{}\" data-quantity=\"{}\"", esc(s.name), q.key));
  }
  return h;
}

/// Time histories of a single case (or a non-study): one plot per probe and quantity.
std::string section_histories(Results& r) {
  std::string h;
  const Case& first = r.cases.front();
  const Timeline tl = timeline(r, first);
  for (const auto& p : first.json["probes"].keys()) {
    for (const auto& q : kQuantities) {
      std::vector<std::string> panels;
      for (std::size_t i = 0; i < r.cases.size() && i < palette().size(); ++i)
        panels.push_back(history_panel(r, r.cases[i].name, p, q, tl, false, 880));
      h += figure(fmt::format("fig-history-{}-{}", slug(p), q.key), panel_grid(panels),
                  fmt::format("{} at <code>{}</code>; rings mark the {} value.", q.name, esc(p),
                              quantity_word(q)),
                  fmt::format(" data-probe=\"{}\" data-quantity=\"{}\"", esc(p), q.key));
    }
  }
  if (r.cases.size() > palette().size())
    h += fmt::format("<p>Only the first {} cases are drawn.</p>\n", palette().size());
  return h.empty() ? "<p>The results name no probes.</p>\n" : h;
}

// The paper's explanations cite peaks of the acceleration at frequencies no table shows:
// its spectrum per scheme (baseline and the scheme's cases), from the histories.
std::string section_spectra(Results& r) {
  std::string h;
  const std::string column = r.probe + ".a_m_s2";
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;
  if (r.is_study()) {
    for (const auto& s : r.schemes) {
      std::vector<std::string> names{r.baseline};
      names.insert(names.end(), s.cases.begin(), s.cases.end());
      groups.push_back({s.label, names});
    }
  } else {
    std::vector<std::string> names;
    for (const auto& c : r.cases) names.push_back(c.name);
    groups.push_back({"", names});
  }
  const Case& base = r.reference_case();
  std::vector<VerticalMarker> modes;
  const auto f = base.json["modal"]["frequencies_hz"].numbers();
  for (std::size_t i = 0; i < f.size() && i < 1; ++i)
    modes.push_back({f[i], fmt::format("f\u2081 = {:.2f} Hz", f[i])});
  int k = 0;
  for (const auto& [label, names] : groups) {
    LinePlot plot;
    plot.x_label = "frequency f (Hz)";
    plot.y_label = "acceleration PSD ((m/s\u00b2)\u00b2/Hz)";
    plot.log_x = plot.log_y = true;
    plot.height = 300;
    plot.vmarkers = modes;
    for (const auto& name : names) {
      const CsvTable* hist = r.history(name);
      if (!hist || !hist->column("t_s") || !hist->column(column)) continue;
      Spectrum sp = welch_psd(*hist->column("t_s"), *hist->column(column), 4.0);
      LineSeries s;
      s.label = case_label(r, name);
      for (std::size_t i = 0; i < sp.f_hz.size(); ++i)
        if (sp.f_hz[i] >= 0.3 && sp.f_hz[i] <= 60) {
          s.x.push_back(sp.f_hz[i]);
          s.y.push_back(sp.psd[i]);
        }
      s.colour = r.colour_of(name);
      if (name == r.baseline && names.size() > 1) s.stroke = kBackdrop;
      s.width = 1.3;
      plot.series.push_back(std::move(s));
    }
    if (plot.series.empty()) continue;
    plot.title = fmt::format("Acceleration spectrum at {}{}", r.probe,
                             label.empty() ? std::string() : ": " + label);
    h += figure(fmt::format("fig-psd-{}", k++), render_line_plot(plot),
                fmt::format("Power spectral density of the vertical acceleration at <code>{}</code>"
                            "{} (Welch, 4 s Hann windows, 50 % overlap; baseline grey). The "
                            "dotted line is the baseline's first frequency.",
                            esc(r.probe), label.empty() ? std::string() : ", " + esc(label)),
                " data-figure=\"psd\"");
  }
  if (h.empty()) return {};
  return "<p>Where in frequency the acceleration at the probe lies, per scheme: a scheme that "
         "stiffens the deck moves and lowers the peaks of the local deck modes; one that "
         "stiffens the arch acts on the low, global modes.</p>\n" +
         h;
}

std::string section_monte_carlo(Results& r) {
  std::vector<const Case*> with;
  for (const auto& c : r.cases)
    if (c.json["realisations"].exists()) with.push_back(&c);
  if (with.empty()) return {};
  const bool has_paper = r.root["paper_reference"]["cases"].exists();
  std::string h = fmt::format(
      "<p>Each case was run over several road-roughness realisations (seeds). Bars show the "
      "mean of the peak response at <code>{}</code>, whiskers \u00b1 one standard deviation, "
      "dots the individual realisations; the ring is the primary realisation (the one the "
      "tables and histories show){}.</p>\n",
      esc(r.probe), has_paper ? ", the black tick the paper's value" : "");
  Table t({"Case", "Realisations", "Seeds", "Deflection (mm)", "Acceleration (m/s\u00b2)",
           "Velocity (mm/s)"});
  t.caption("Mean \u00b1 standard deviation of the peaks over the road realisations");
  for (const Case* c : with) {
    JsonView re = c->json["realisations"];
    std::vector<std::string> row{swatch(r.colour_of(c->name)) + esc(c->label),
                                 esc(re["count"].text())};
    std::string seeds;
    auto sv = re["seeds"].numbers();
    for (std::size_t i = 0; i < sv.size() && i < 12; ++i)
      seeds += (i ? ", " : "") + fmt::format("{:.0f}", sv[i]);
    if (sv.size() > 12) seeds += ", \u2026";
    row.push_back(seeds);
    for (const auto& q : kQuantities) {
      JsonView st = re[r.probe][q.summary_key];
      auto m = st["mean"].number(), sd = st["std"].number();
      row.push_back(m ? num(*m * q.scale) + " \u00b1 " + num(sd.value_or(0) * q.scale) : "");
    }
    t.row(row, {false, true, false, true, true, true});
  }
  h += t.html();
  JsonView paper = r.root["paper_reference"]["cases"];
  for (const auto& q : kQuantities) {
    BarChart chart;
    chart.value_label = fmt::format("{} ({}), {}", q.name, q.unit, quantity_word(q));
    chart.title = fmt::format("{} over the road realisations", q.name);
    if (has_paper) chart.reference_label = "paper (its Tables 4\u20136)";
    for (const Case* c : with) {
      JsonView st = c->json["realisations"][r.probe][q.summary_key];
      auto m = st["mean"].number();
      if (!m) continue;
      BarRow row;
      row.label = c->label;
      row.value = *m * q.scale;
      row.spread = st["std"].number().value_or(0) * q.scale;
      for (double v : st["values"].numbers()) row.samples.push_back(v * q.scale);
      // The primary realisation is the first seed (summary.json "seeds" order).
      if (!row.samples.empty()) row.highlight = 0;
      row.colour = r.colour_of(c->name);
      if (auto p = paper[c->name][q.summary_key].number()) {
        row.reference = *p * q.scale;
        row.has_reference = true;
      }
      chart.rows.push_back(std::move(row));
    }
    if (chart.rows.empty()) continue;
    h += figure(fmt::format("fig-mc-{}", q.key), render_bar_chart(chart),
                fmt::format("{}: mean \u00b1 standard deviation over the realisations; ring: "
                            "primary realisation{}.",
                            q.name, has_paper ? "; tick: the paper" : ""),
                fmt::format(" data-quantity=\"{}\"", q.key));
  }
  return h;
}

// Where in frequency the probe acceleration sits, per case: the global arch-deck modes
// lie low, the deck's local modes high, and a reinforcement may act on one and not the
// other. Bands and shares come from summary.json ("acceleration_spectrum").
std::string section_acceleration_bands(Results& r) {
  std::vector<const Case*> with;
  for (const auto& c : r.cases)
    if (c.json["acceleration_spectrum"][r.probe]["bands"].size() > 0) with.push_back(&c);
  if (with.empty()) return {};
  JsonView first = with.front()->json["acceleration_spectrum"][r.probe]["bands"];
  std::vector<std::string> head{"Case", "RMS (m/s\u00b2)"};
  for (std::size_t i = 0; i < first.size(); ++i) {
    auto lo = first.at(i)["from_hz"].number();
    auto hi = first.at(i)["to_hz"].number();
    head.push_back(hi ? fmt::format("{:g}\u2013{:g} Hz", lo.value_or(0), *hi)
                      : fmt::format("above {:g} Hz", lo.value_or(0)));
  }
  Table t(head, true);
  t.caption(
      fmt::format("RMS of the acceleration at <code>{}</code> by frequency band", esc(r.probe)));
  for (const Case* c : with) {
    JsonView sp = c->json["acceleration_spectrum"][r.probe];
    std::vector<std::string> row{esc(c->label), num_opt(sp["rms_m_s2"].number())};
    std::vector<bool> numeric{false, true};
    JsonView bands = sp["bands"];
    for (std::size_t i = 0; i < first.size(); ++i) {
      JsonView b = bands.at(i);
      auto rms = b["rms_m_s2"].number(), share = b["mean_square_share"].number();
      row.push_back(rms ? fmt::format("{} <span class=\"delta\">({:.0f}%)</span>", num(*rms),
                                      100.0 * share.value_or(0))
                        : "");
      numeric.push_back(true);
    }
    t.row(row, numeric);
  }
  return fmt::format(
             "<p>RMS of the vertical acceleration at <code>{}</code> over the whole run of the "
             "primary realisation, split by frequency band (in brackets: the band's share of the "
             "mean square). Below 2 Hz lie the lowest, global modes of arch and deck; above lie "
             "the higher-order modes and the deck's local modes.</p>\n",
             esc(r.probe)) +
         t.html();
}

std::string section_paper(Results& r) {
  JsonView ref = r.root["paper_reference"];
  if (!ref.exists()) return {};
  std::string h;
  h += "<p class=\"citation\">Compared with: <cite>Reinforcement Effect Evaluation on Dynamic "
       "Characteristics of an Arch Bridge Based on Vehicle-Bridge Coupled Vibration "
       "Analysis</cite> (research article; the project's copy names no authors, journal or "
       "year). Its Section 4 studies the three reinforcement schemes; Tables 4\u20136 give the "
       "peak responses at the main-span centre compared here";
  if (auto src = ref["source"].string()) h += " (the study's reference: " + esc(*src) + ")";
  h += ".</p>\n";
  JsonView cases = ref["cases"];
  std::vector<std::string> names;
  const auto keys = cases.keys();
  for (const auto& c : r.cases)
    if (std::find(keys.begin(), keys.end(), c.name) != keys.end()) names.push_back(c.name);
  for (const auto& k : keys)
    if (std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);

  // The claims are about reductions: paper against vbi (primary realisation) and vbi
  // paired over the realisations, mean +- standard error, one chart per quantity.
  JsonView pbase = cases[r.baseline];
  if (r.is_study() && pbase.exists()) {
    h += "<h3>Reductions: the paper against vbi</h3>\n";
    h += "<p>Per case, three bars: the paper's reduction (pale), vbi's in the primary road "
         "realisation (solid), and vbi's paired seed by seed with the baseline over all "
         "realisations (mean, whiskers \u00b1 one standard error). Where the whiskers do not "
         "reach the paper's bar, the difference is not the road's scatter.</p>\n";
    Table tr({"Case", "Response", "Paper reduction", "vbi reduction", "Difference (points)",
              "vbi, paired over realisations"});
    tr.caption("Reductions against the baseline: the paper and vbi");
    for (const auto& q : kQuantities) {
      BarChart chart;
      chart.value_label = fmt::format("reduction of the peak {} against the baseline (%)", q.key);
      chart.title = fmt::format("{} reduction: paper and vbi", q.name);
      for (const auto& name : names) {
        if (name == r.baseline) continue;
        const Case* c = r.find_case(name);
        auto pr = paper_reduction(r, name, q);
        if (!pr || !c) continue;
        auto vr = case_reduction(r, *c, q);
        JsonView pq = c->json["reduction_vs_baseline_realisations_percent"][r.probe][q.key];
        auto m = pq["mean"].number(), se = pq["stderr"].number();
        const int colour = r.colour_of(name);
        chart.rows.push_back({"paper", *pr, 0, {}, colour, 0.22, -1, 0, false, c->label});
        if (vr) chart.rows.push_back({"vbi", *vr, 0, {}, colour, 0.8, -1, 0, false, c->label});
        if (m && se)
          chart.rows.push_back({fmt::format("vbi, {} roads", pq["count"].text()),
                                *m,
                                *se,
                                {},
                                colour,
                                0.5,
                                -1,
                                0,
                                false,
                                c->label});
        tr.row({swatch(colour) + esc(c->label), q.name, pct(*pr), vr ? pct(*vr) : "",
                vr ? signed1(*vr - *pr) : "",
                m && se ? fmt::format("{:.1f} \u00b1 {:.1f}%", *m, *se) : std::string()},
               {false, false, true, true, true, true});
      }
      if (chart.rows.empty()) continue;
      h += figure(fmt::format("fig-paper-{}", q.key), render_bar_chart(chart),
                  fmt::format("{} reduction per case: paper (pale), vbi primary realisation "
                              "(solid), vbi paired over the realisations (\u00b1 standard "
                              "error).",
                              q.name),
                  fmt::format(" data-figure=\"paper-reductions\" data-quantity=\"{}\"", q.key));
    }
    if (tr.rows() > 0) h += tr.html();
  }

  // Magnitudes compared, so that "-44 %" reads "vbi's response is 44 % smaller" for a
  // deflection (negative) and for the absolute maxima alike.
  Table t({"Case", "Response", "Paper", "vbi", "vbi magnitude vs paper"});
  t.caption("Peak responses at the main-span centre: the paper's Tables 4\u20136 and vbi");
  for (const auto& name : names) {
    const Case* c = r.find_case(name);
    for (const auto& q : kQuantities) {
      auto p = cases[name][q.summary_key].number();
      if (!p) continue;
      std::optional<double> v;
      if (c) v = probe_value(*c, r.probe, q.summary_key);
      std::string diff;
      if (v && *p != 0) diff = signed1(100.0 * (std::abs(*v) / std::abs(*p) - 1.0)) + "%";
      t.row({(c ? swatch(r.colour_of(name)) : std::string()) + esc(c ? c->label : name),
             fmt::format("{} ({})", q.name, q.unit), num(*p * q.scale), v ? num(*v * q.scale) : "",
             diff},
            {false, false, true, true, true});
    }
  }
  h += "<h3>Peak values</h3>\n" + t.html();

  // Peak response against truck weight (written by the physics work when present).
  JsonView tw = r.root["truck_weight_scaling"];
  if (tw["rows"].size() > 0) {
    Table tt({"Case", "Vehicle", "Weight (kN)", "w<sub>min</sub> (mm)", "|v|<sub>max</sub> (mm/s)",
              "|a|<sub>max</sub> (m/s\u00b2)"});
    tt.caption(fmt::format("Peak response against truck weight at <code>{}</code>",
                           esc(tw["probe"].string().value_or(r.probe))));
    for (std::size_t i = 0; i < tw["rows"].size(); ++i) {
      JsonView row = tw["rows"].at(i);
      const std::string cname = row["case"].text();
      auto mm = [](std::optional<double> v) { return v ? num(*v * 1000) : std::string(); };
      tt.row({(r.find_case(cname) ? swatch(r.colour_of(cname)) : std::string()) +
                  esc(case_label(r, cname)),
              esc(row["vehicle"].text()), num_opt(row["weight_kN"].number()),
              mm(row["deflection_min_m"].number()), mm(row["velocity_absmax_m_s"].number()),
              num_opt(row["acceleration_absmax_m_s2"].number())},
             {false, false, true, true, true, true});
    }
    h += "<h3 id=\"truck-weight\">Peak response against truck weight</h3>\n" + tt.html();
    std::string text;
    if (auto pd = tw["paper_deflection_min_m"].number())
      text += fmt::format("The paper's deflection is {} mm. ", num(*pd * 1000));
    text += esc(tw["explanation"].text());
    if (!text.empty()) h += "<p>" + text + "</p>\n";
  }

  JsonView why = ref["explanations"];
  if (why.size() > 0) {
    h += "<h3>Why vbi differs</h3>\n<ul>\n";
    for (std::size_t i = 0; i < why.size(); ++i) h += "<li>" + esc(why.at(i).text()) + "</li>\n";
    h += "</ul>\n";
  }
  return h;
}

std::string section_vehicle_responses(Results& r) {
  std::string h;
  Table t({"Case", "Vehicle", "|a<sub>body</sub>|<sub>max</sub> (m/s\u00b2)", "Contact losses",
           "Loss events (t s, tyre, duration s)"},
          true);
  t.caption("Body acceleration peaks and contact losses");
  BarChart body;
  body.value_label = "peak vertical body acceleration |a| (m/s\u00b2)";
  body.title = "Peak body acceleration per case";
  for (const auto& c : r.cases) {
    JsonView vs = c.json["vehicles"];
    for (std::size_t i = 0; i < vs.size(); ++i) {
      JsonView v = vs.at(i);
      std::string events;
      JsonView ev = v["contact_loss_events"];
      for (std::size_t k = 0; k < ev.size() && k < 8; ++k) {
        JsonView e = ev.at(k);
        events += fmt::format("{}{} s, {}, {} s", k ? "; " : "", num_opt(e["t_s"].number()),
                              esc(e["tyre"].text()), num_opt(e["duration_s"].number()));
      }
      if (ev.size() > 8) events += fmt::format("; \u2026 ({} in all)", ev.size());
      t.row({swatch(r.colour_of(c.name)) + esc(c.label), esc(v["name"].text()),
             num_opt(v["body_vertical_acceleration_absmax_m_s2"].number()),
             esc(v["contact_losses"].text()), events},
            {false, false, true, true, false});
      if (auto a = v["body_vertical_acceleration_absmax_m_s2"].number())
        body.rows.push_back({vs.size() > 1 ? c.label + ", " + v["name"].text() : c.label,
                             *a,
                             0,
                             {},
                             r.colour_of(c.name),
                             0.55,
                             -1,
                             0,
                             false,
                             {}});
    }
  }
  if (t.rows() == 0) return {};
  h += t.html();
  if (!body.rows.empty())
    h += figure("fig-vehicle-body-peaks", render_bar_chart(body),
                "Peak vertical acceleration of the vehicle body at its centre of mass, per case "
                "(the weighted comfort values are in the comfort section).");
  // Tyre forces of the baseline, one panel per axle: the solver writes
  // "{vehicle}.{tyre}.force_N" with tyres such as "axle1-left".
  const Case& base = r.reference_case();
  const CsvTable* hist = r.history(base.name);
  JsonView vs = base.json["vehicles"];
  const Timeline tl = timeline(r, base);
  for (std::size_t i = 0; hist && hist->column("t_s") && i < vs.size(); ++i) {
    const std::string vname = vs.at(i)["name"].text();
    const std::string prefix = vname + ".", suffix = ".force_N";
    std::vector<std::pair<std::string, LinePlot>> axles;  // axle name -> its panel
    for (std::size_t k = 0; k < hist->header.size(); ++k) {
      const std::string& col = hist->header[k];
      if (col.size() <= prefix.size() + suffix.size() || col.rfind(prefix, 0) != 0 ||
          col.compare(col.size() - suffix.size(), suffix.size(), suffix) != 0)
        continue;
      const std::string tyre =
          col.substr(prefix.size(), col.size() - prefix.size() - suffix.size());
      const std::string axle = tyre.substr(0, tyre.find('-'));
      auto it =
          std::find_if(axles.begin(), axles.end(), [&](const auto& a) { return a.first == axle; });
      if (it == axles.end()) {
        LinePlot p;
        p.x_label = "time t (s)";
        p.y_label = "tyre force (kN, compression +)";
        p.include_zero_y = true;
        p.width = 440;
        p.height = 220;
        p.vmarkers = tl.markers;
        p.title = fmt::format("Tyre forces of {}, {}", vname, axle);
        axles.push_back({axle, p});
        it = std::prev(axles.end());
      }
      LineSeries s;
      s.label = tyre;
      s.x = *hist->column("t_s");
      for (double v : hist->columns[k]) s.y.push_back(v / 1000);
      s.colour = static_cast<int>(it->second.series.size()) + 1;
      s.dash = static_cast<int>(it->second.series.size());
      s.width = 1.0;
      it->second.series.push_back(std::move(s));
    }
    if (axles.empty()) {
      r.note(fmt::format("histories/{}.csv has no {}*{} columns: no tyre-force plot", base.name,
                         prefix, suffix));
      continue;
    }
    std::vector<std::string> panels;
    for (const auto& [axle, plot] : axles) panels.push_back(render_line_plot(plot));
    h += figure(fmt::format("fig-vehicle-{}-tyres", slug(vname)), panel_grid(panels),
                fmt::format("Tyre forces of <code>{}</code> in {}, one panel per axle; a force "
                            "reaching zero is a contact loss.",
                            esc(vname), esc(base.label)),
                " data-figure=\"tyre-forces\"");
  }
  return h;
}

}  // namespace vbi::report
