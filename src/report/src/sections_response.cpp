// Sections on what the bridge and vehicles did: peak responses, the ranking of the
// schemes, time histories, acceleration spectra, Monte Carlo statistics, the paper.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "html.h"
#include "sections.h"
#include "vbi/report/svg_plot.h"

namespace vbi::report {

/// Schemes ranked by the mean of the three reductions of their best case.
std::string section_ranking(Results& r) {
  struct Entry {
    const Scheme* scheme;
    std::string best_case;
    double best_mean = -1e300;
    double scheme_mean = 0;
    std::vector<double> best_reductions;
  };
  std::vector<Entry> entries;
  for (const auto& s : r.schemes) {
    Entry e{&s, "", -1e300, 0, {}};
    int n = 0;
    for (const auto& cname : s.cases) {
      const Case* c = r.find_case(cname);
      std::vector<double> red;
      for (const auto& q : kQuantities)
        if (auto v = case_reduction(r, *c, q)) red.push_back(*v);
      if (red.size() != std::size(kQuantities)) continue;
      double mean = (red[0] + red[1] + red[2]) / 3.0;
      e.scheme_mean += mean;
      ++n;
      if (mean > e.best_mean) {
        e.best_mean = mean;
        e.best_case = cname;
        e.best_reductions = red;
      }
    }
    if (n == 0) continue;
    e.scheme_mean /= n;
    entries.push_back(std::move(e));
  }
  if (entries.empty())
    return "<p>No scheme has all three reductions at the compared probe, so no ranking is "
           "possible.</p>\n";
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.best_mean > b.best_mean; });
  std::string h = fmt::format(
      "<p>Each scheme is scored by its best case: the mean of the reductions of "
      "peak deflection, acceleration and velocity at <code>{}</code> against the "
      "baseline (positive = smaller response). The mean over all cases of a scheme "
      "is shown as well.</p>\n",
      esc(r.probe));
  Table t({"Rank", "Scheme", "Best case", "Deflection reduction", "Acceleration reduction",
           "Velocity reduction", "Mean (best case)", "Mean (all cases of the scheme)"});
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    t.row({fmt::format("{}", i + 1), esc(e.scheme->label), esc(case_label(r, e.best_case)),
           pct(e.best_reductions[0]), pct(e.best_reductions[1]), pct(e.best_reductions[2]),
           "<strong>" + pct(e.best_mean) + "</strong>", pct(e.scheme_mean)},
          {false, false, false, true, true, true, true, true});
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
      {"Case", "Probe", "w<sub>min</sub> (mm)", "w<sub>max</sub> (mm)", "|v|<sub>max</sub> (m/s)",
       "|a|<sub>max</sub> (m/s\u00b2)", "w<sub>static,min</sub> (mm)", "DAF"},
      true);
  for (const auto& c : r.cases) {
    for (const auto& p : c.json["probes"].keys()) {
      JsonView pr = c.json["probes"][p];
      auto mm = [&](const char* k) {
        auto v = pr[k].number();
        return v ? num(*v * 1000) : std::string();
      };
      t.row({esc(c.label), code(p), mm("deflection_min_m"), mm("deflection_max_m"),
             num_opt(pr["velocity_absmax_m_s"].number()),
             num_opt(pr["acceleration_absmax_m_s2"].number()), mm("deflection_static_min_m"),
             num_opt(pr["daf"].number())},
            {false, false, true, true, true, true, true, true});
    }
  }
  return "<p>Peak responses of every case at every probe (upward positive; DAF = dynamic over "
         "quasi-static minimum deflection).</p>\n" +
         t.html();
}

/// One history plot of quantity q at `probe` overlaying `cases` (first drawn black).
static std::string history_figure(Results& r, const std::string& id,
                                  const std::vector<std::string>& cases, const std::string& probe,
                                  const Quantity& q, const std::string& caption,
                                  const std::string& data_attrs) {
  LinePlot plot;
  plot.x_label = "time t (s)";
  plot.y_label = q.history_axis;
  plot.include_zero_y = true;
  const std::string column = probe + q.column;
  std::vector<std::string> missing;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const CsvTable* hist = r.history(cases[i]);
    if (!hist) continue;
    const auto* t = hist->column("t_s");
    const auto* y = hist->column(column);
    if (!t || !y) {
      missing.push_back(cases[i]);
      continue;
    }
    LineSeries s;
    s.label = case_label(r, cases[i]);
    s.x = *t;
    s.y.reserve(y->size());
    for (double v : *y) s.y.push_back(v * q.scale);
    s.colour = static_cast<int>(i);
    s.dash = static_cast<int>(i);
    s.width = i == 0 ? 1.5 : 1.3;
    plot.series.push_back(std::move(s));
  }
  for (const auto& m : missing)
    r.note(fmt::format("histories/{}.csv has no column '{}'", m, column));
  std::string body = plot.series.empty() ? "<p class=\"missing\">No history data for this plot.</p>"
                                         : render_line_plot(plot);
  return figure(id, body, caption, data_attrs);
}

std::string section_scheme(Results& r, const Scheme& s) {
  std::string h;
  std::vector<std::string> cases{r.baseline};
  for (const auto& c : s.cases) cases.push_back(c);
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
  const std::string sid = slug(s.name);
  for (const auto& q : kQuantities) {
    std::string caption = fmt::format("{} at <code>{}</code>: {} against the baseline.", q.name,
                                      esc(r.probe), esc(s.label));
    h +=
        history_figure(r, fmt::format("fig-{}-{}", sid, q.key), cases, r.probe, q, caption,
                       fmt::format(" data-scheme=\"{}\" data-quantity=\"{}\"", esc(s.name), q.key));
  }
  return h;
}

/// Time histories of a single case (or a non-study): one plot per probe and quantity.
std::string section_histories(Results& r) {
  std::string h;
  std::vector<std::string> names;
  for (const auto& c : r.cases) names.push_back(c.name);
  if (names.size() > palette().size()) names.resize(palette().size());
  const Case& first = r.cases.front();
  for (const auto& p : first.json["probes"].keys()) {
    for (const auto& q : kQuantities) {
      h += history_figure(r, fmt::format("fig-history-{}-{}", slug(p), q.key), names, p, q,
                          fmt::format("{} at <code>{}</code>.", q.name, esc(p)),
                          fmt::format(" data-probe=\"{}\" data-quantity=\"{}\"", esc(p), q.key));
    }
  }
  if (r.cases.size() > names.size())
    h += fmt::format("<p>Only the first {} cases are drawn.</p>\n", names.size());
  return h.empty() ? "<p>The results name no probes.</p>\n" : h;
}

std::string section_monte_carlo(Results& r) {
  std::vector<const Case*> with;
  for (const auto& c : r.cases)
    if (c.json["realisations"].exists()) with.push_back(&c);
  if (with.empty()) return {};
  std::string h = fmt::format(
      "<p>Each case was run over several road-roughness realisations (seeds). Bars show the "
      "mean of the peak response at <code>{}</code>, whiskers \u00b1 one standard deviation, "
      "dots the individual realisations.</p>\n",
      esc(r.probe));
  Table t({"Case", "Realisations", "Seeds", "Deflection (mm)", "Acceleration (m/s\u00b2)",
           "Velocity (m/s)"});
  for (const Case* c : with) {
    JsonView re = c->json["realisations"];
    std::vector<std::string> row{esc(c->label), esc(re["count"].text())};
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
  // Colour by scheme so the chart reads like the history plots: baseline black.
  auto colour_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < r.schemes.size(); ++i)
      for (const auto& c : r.schemes[i].cases)
        if (c == name) return static_cast<int>(i % (palette().size() - 2)) + 1;
    return 0;
  };
  for (const auto& q : kQuantities) {
    BarChart chart;
    chart.value_label =
        fmt::format("{} ({}){}", q.name, q.unit,
                    std::string(q.key) == "deflection" ? ", most negative" : ", peak magnitude");
    for (const Case* c : with) {
      JsonView st = c->json["realisations"][r.probe][q.summary_key];
      auto m = st["mean"].number();
      if (!m) continue;
      BarRow row;
      row.label = c->label;
      row.value = *m * q.scale;
      row.spread = st["std"].number().value_or(0) * q.scale;
      for (double v : st["values"].numbers()) row.samples.push_back(v * q.scale);
      row.colour = colour_of(c->name);
      chart.rows.push_back(std::move(row));
    }
    if (chart.rows.empty()) continue;
    h += figure(fmt::format("fig-mc-{}", q.key), render_bar_chart(chart),
                fmt::format("{}: mean \u00b1 standard deviation over the realisations.", q.name),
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
  if (auto src = ref["source"].string()) h += "<p>Reference: " + esc(*src) + ".</p>\n";
  // Magnitudes compared, so that "-44 %" reads "vbi's response is 44 % smaller" for a
  // deflection (negative) and for the absolute maxima alike.
  Table t({"Case", "Response", "Paper", "vbi", "vbi magnitude vs paper"});
  JsonView cases = ref["cases"];
  // In the study's case order (baseline first as the study lists it), then any name the
  // results do not hold.
  std::vector<std::string> names;
  const auto keys = cases.keys();
  for (const auto& c : r.cases)
    if (std::find(keys.begin(), keys.end(), c.name) != keys.end()) names.push_back(c.name);
  for (const auto& k : keys)
    if (std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
  for (const auto& name : names) {
    const Case* c = r.find_case(name);
    for (const auto& q : kQuantities) {
      auto p = cases[name][q.summary_key].number();
      if (!p) continue;
      std::optional<double> v;
      if (c) v = probe_value(*c, r.probe, q.summary_key);
      std::string diff;
      if (v && *p != 0) diff = signed1(100.0 * (std::abs(*v) / std::abs(*p) - 1.0)) + "%";
      t.row({esc(c ? c->label : name), fmt::format("{} ({})", q.name, q.unit), num(*p * q.scale),
             v ? num(*v * q.scale) : "", diff},
            {false, false, true, true, true});
    }
  }
  h += t.html();
  JsonView why = ref["explanations"];
  if (why.size() > 0) {
    h += "<h3>Why vbi differs</h3>\n<ul>\n";
    for (std::size_t i = 0; i < why.size(); ++i) h += "<li>" + esc(why.at(i).text()) + "</li>\n";
    h += "</ul>\n";
  }
  // summary.json truck_weight_scaling (docs/results-format.md): the baseline bridge under
  // trucks of different weight, and the computed sentence on how far weight explains the gap.
  JsonView ws = r.root["truck_weight_scaling"];
  if (ws.exists() && ws["rows"].size() > 0) {
    h += "<h3>Scaling with truck weight</h3>\n";
    Table tw({"Case", "Vehicle", "Weight (kN)", "Deflection min (mm)", "|v| max (m/s)",
              "|a| max (m/s^2)"});
    for (std::size_t i = 0; i < ws["rows"].size(); ++i) {
      JsonView row = ws["rows"].at(i);
      tw.row({esc(row["case"].text()), esc(row["vehicle"].text()),
              num(row["weight_kN"].number().value_or(0.0)),
              num(1e3 * row["deflection_min_m"].number().value_or(0.0)),
              num(row["velocity_absmax_m_s"].number().value_or(0.0)),
              num(row["acceleration_absmax_m_s2"].number().value_or(0.0))},
             {false, false, true, true, true, true});
    }
    h += tw.html();
    if (auto e = ws["explanation"].string()) h += "<p>" + esc(*e) + "</p>\n";
  }
  // The paper's claims are about reductions, so compare those as well.
  JsonView pbase = cases[r.baseline];
  if (r.is_study() && pbase.exists()) {
    Table tr({"Case", "Response", "Paper reduction", "vbi reduction", "Difference (points)",
              "vbi, paired over realisations"});
    int rows = 0;
    for (const auto& name : names) {
      if (name == r.baseline) continue;
      const Case* c = r.find_case(name);
      for (const auto& q : kQuantities) {
        auto pr = reduction(cases[name][q.summary_key].number(), pbase[q.summary_key].number());
        std::optional<double> vr;
        if (c) vr = case_reduction(r, *c, q);
        if (!pr) continue;
        std::string paired;
        if (c) {
          JsonView pq = c->json["reduction_vs_baseline_realisations_percent"][r.probe][q.key];
          auto m = pq["mean"].number(), se = pq["stderr"].number();
          if (m && se) paired = fmt::format("{:.1f} \u00b1 {:.1f}%", *m, *se);
        }
        tr.row({esc(c ? c->label : name), q.name, pct(*pr), vr ? pct(*vr) : "",
                vr ? signed1(*vr - *pr) : "", paired},
               {false, false, true, true, true, true});
        ++rows;
      }
    }
    if (rows > 0) {
      h += "<h3>Reductions against the baseline</h3>\n";
      h += "<p>The vbi reduction is that of the primary road realisation, as in the paper's "
           "tables. The last column pairs every realisation with the baseline's realisation of "
           "the same seed: mean \u00b1 standard error of those reductions. A difference smaller "
           "than about twice the standard error cannot be told from the road's scatter.</p>\n";
      h += tr.html();
    }
  }
  return h;
}

std::string section_vehicle_responses(Results& r) {
  std::string h;
  Table t({"Case", "Vehicle", "|a<sub>body</sub>|<sub>max</sub> (m/s\u00b2)", "Contact losses",
           "Loss events (t s, tyre, duration s)"},
          true);
  int rows = 0;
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
      t.row({esc(c.label), esc(v["name"].text()),
             num_opt(v["body_vertical_acceleration_absmax_m_s2"].number()),
             esc(v["contact_losses"].text()), events},
            {false, false, true, true, false});
      ++rows;
    }
  }
  if (rows == 0) return {};
  h += t.html();
  // Histories of the vehicle: body acceleration of every case, tyre forces of the first case.
  const Case& base = r.is_study() ? *r.find_case(r.baseline) : r.cases.front();
  JsonView vs = base.json["vehicles"];
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const std::string vname = vs.at(i)["name"].text();
    std::vector<std::string> names{base.name};
    for (const auto& c : r.cases)
      if (c.name != base.name && names.size() < palette().size()) names.push_back(c.name);
    LinePlot acc;
    acc.x_label = "time t (s)";
    acc.y_label = "body acceleration (m/s\u00b2)";
    for (std::size_t k = 0; k < names.size(); ++k) {
      const CsvTable* hist = r.history(names[k]);
      if (!hist || !hist->column("t_s") || !hist->column(vname + ".body_a_m_s2")) continue;
      acc.series.push_back({case_label(r, names[k]), *hist->column("t_s"),
                            *hist->column(vname + ".body_a_m_s2"), static_cast<int>(k),
                            static_cast<int>(k), k == 0 ? 1.5 : 1.2});
    }
    if (!acc.series.empty())
      h += figure(fmt::format("fig-vehicle-{}-acceleration", slug(vname)), render_line_plot(acc),
                  fmt::format("Vertical acceleration of the body of <code>{}</code> at its "
                              "centre of mass.",
                              esc(vname)));
    const CsvTable* hist = r.history(base.name);
    if (!hist || !hist->column("t_s")) continue;
    LinePlot force;
    force.x_label = "time t (s)";
    force.y_label = "tyre force (kN, compression +)";
    const std::string prefix = vname + ".";
    for (std::size_t k = 0; k < hist->header.size() && force.series.size() < palette().size();
         ++k) {
      const std::string& col = hist->header[k];
      if (col.rfind(prefix, 0) != 0 || col.find("tyre") == std::string::npos || col.size() < 2 ||
          col.substr(col.size() - 2) != "_N")
        continue;
      LineSeries s;
      s.label = col.substr(prefix.size(), col.size() - prefix.size() - 2);
      std::replace(s.label.begin(), s.label.end(), '_', ' ');
      s.x = *hist->column("t_s");
      for (double v : hist->columns[k]) s.y.push_back(v / 1000);
      s.colour = static_cast<int>(force.series.size());
      s.width = 1.0;
      force.series.push_back(std::move(s));
    }
    force.include_zero_y = true;
    if (!force.series.empty())
      h += figure(fmt::format("fig-vehicle-{}-tyres", slug(vname)), render_line_plot(force),
                  fmt::format("Tyre forces of <code>{}</code> in {}; a force reaching zero "
                              "is a contact loss.",
                              esc(vname), esc(base.label)));
  }
  return h;
}

}  // namespace vbi::report
