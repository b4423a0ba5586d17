#include "analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <unsupported/Eigen/FFT>

#include "html.h"

namespace vbi::report {

namespace {

std::vector<RankEntry> rank_by(
    const Results& r,
    const std::function<std::optional<double>(const std::string&, const Quantity&)>& red) {
  std::vector<RankEntry> entries;
  for (const auto& s : r.schemes) {
    RankEntry e;
    e.scheme = &s;
    e.best_mean = -1e300;
    int n = 0;
    for (const auto& cname : s.cases) {
      std::vector<double> v;
      for (const auto& q : kQuantities)
        if (auto x = red(cname, q)) v.push_back(*x);
      if (v.size() != std::size(kQuantities)) continue;
      const double mean = (v[0] + v[1] + v[2]) / 3.0;
      e.scheme_mean += mean;
      ++n;
      if (mean > e.best_mean) {
        e.best_mean = mean;
        e.best_case = cname;
        e.best_reductions = v;
      }
    }
    if (n == 0) continue;
    e.scheme_mean /= n;
    entries.push_back(std::move(e));
  }
  std::stable_sort(entries.begin(), entries.end(), [](const RankEntry& a, const RankEntry& b) {
    return a.best_mean > b.best_mean;
  });
  return entries;
}

double interpolate_time(const std::vector<double>& t, const std::vector<double>& x, double xb) {
  for (std::size_t i = 1; i < t.size() && i < x.size(); ++i) {
    const double a = x[i - 1] - xb, b = x[i] - xb;
    if ((a <= 0 && b >= 0) || (a >= 0 && b <= 0)) {
      if (a == b) return t[i - 1];
      return t[i - 1] + (t[i] - t[i - 1]) * (a / (a - b));
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::vector<RankEntry> rank_schemes(const Results& r) {
  return rank_by(r, [&](const std::string& name, const Quantity& q) -> std::optional<double> {
    const Case* c = r.find_case(name);
    return c ? case_reduction(r, *c, q) : std::nullopt;
  });
}

std::optional<double> paper_reduction(const Results& r, const std::string& name,
                                      const Quantity& q) {
  JsonView cases = r.root["paper_reference"]["cases"];
  return reduction(cases[name][q.summary_key].number(), cases[r.baseline][q.summary_key].number());
}

std::vector<RankEntry> rank_schemes_by_paper(const Results& r) {
  if (!r.root["paper_reference"]["cases"].exists() || !r.is_study()) return {};
  return rank_by(
      r, [&](const std::string& name, const Quantity& q) { return paper_reduction(r, name, q); });
}

std::vector<double> span_edges(const Case& c) {
  const auto deck = c.json["model"]["deck_x_m"].numbers();
  if (deck.size() != 2) return {};
  // Span lengths from the model's figures "span 1", "span 2", ... (the arch generator's).
  std::vector<double> edges{deck[0]};
  JsonView figs = c.json["model"]["figures"];
  for (int k = 1; k < 20; ++k) {
    bool found = false;
    for (std::size_t i = 0; i < figs.size(); ++i)
      if (figs.at(i)["name"].text() == fmt::format("span {}", k) &&
          figs.at(i)["value"].is_number()) {
        edges.push_back(edges.back() + *figs.at(i)["value"].number());
        found = true;
      }
    if (!found) break;
  }
  if (edges.size() == 1) edges.push_back(deck[1]);
  return edges;
}

Timeline timeline(const Results& r, const Case& c) {
  Timeline tl;
  JsonView track = c.json["vehicles"].size() > 0 ? c.json["vehicles"].at(0)["track"] : JsonView();
  const auto t = track["t_s"].numbers(), x = track["x_m"].numbers();
  const std::vector<double> edges = span_edges(c);
  if (t.size() < 2 || x.size() != t.size() || edges.size() < 2) return tl;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const double te = interpolate_time(t, x, edges[k]);
    if (!std::isfinite(te)) continue;
    std::string label = k + 1 < edges.size() ? (edges.size() > 2 ? fmt::format("span {}", k + 1)
                                                                 : std::string("on the deck"))
                                             : std::string("off the deck");
    tl.markers.push_back({te, label});
  }
  // The span that holds the compared probe.
  auto px = c.json["probes"][r.probe]["x_m"].number();
  if (!px) return tl;
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    if (*px < edges[k] || *px > edges[k + 1]) continue;
    const double a = interpolate_time(t, x, edges[k]), b = interpolate_time(t, x, edges[k + 1]);
    if (!std::isfinite(a) || !std::isfinite(b)) break;
    // Half a second of lead-in; two seconds after, while the rear axles and the free
    // vibration are still on the span.
    tl.zoom_from_s = std::max(t.front(), std::min(a, b) - 0.5);
    tl.zoom_to_s = std::min(t.back(), std::max(a, b) + 2.0);
    tl.zoom_text = edges.size() > 2 ? fmt::format("while the truck crosses span {} ({} m)", k + 1,
                                                  num(edges[k + 1] - edges[k]))
                                    : "while the truck is on the deck";
  }
  return tl;
}

Spectrum welch_psd(const std::vector<double>& t, const std::vector<double>& y, double segment_s) {
  Spectrum out;
  const std::size_t n = std::min(t.size(), y.size());
  if (n < 64) return out;
  const double dt = (t[n - 1] - t[0]) / static_cast<double>(n - 1);
  if (!(dt > 0)) return out;
  std::size_t m = 1;
  while (static_cast<double>(m) * dt < segment_s && m < n) m <<= 1;
  if (m > n) m >>= 1;
  if (m < 16) return out;
  std::vector<double> w(m);
  double w2 = 0;
  for (std::size_t i = 0; i < m; ++i) {
    w[i] = 0.5 -
           0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(m));
    w2 += w[i] * w[i];
  }
  std::vector<double> acc(m / 2 + 1, 0.0);
  int segments = 0;
  Eigen::FFT<double> fft;
  std::vector<double> seg(m);
  std::vector<std::complex<double>> X;
  for (std::size_t start = 0; start + m <= n; start += m / 2) {
    double mean = 0;
    for (std::size_t i = 0; i < m; ++i) mean += std::isfinite(y[start + i]) ? y[start + i] : 0.0;
    mean /= static_cast<double>(m);
    for (std::size_t i = 0; i < m; ++i)
      seg[i] = ((std::isfinite(y[start + i]) ? y[start + i] : 0.0) - mean) * w[i];
    fft.fwd(X, seg);
    for (std::size_t k = 0; k <= m / 2; ++k) acc[k] += std::norm(X[k]);
    ++segments;
  }
  // One-sided density: 2 |X_k|^2 dt / sum(w^2) (Welch 1967; DC and Nyquist not doubled).
  const double df = 1.0 / (static_cast<double>(m) * dt);
  for (std::size_t k = 1; k <= m / 2; ++k) {
    const double factor = k == m / 2 ? 1.0 : 2.0;
    out.f_hz.push_back(static_cast<double>(k) * df);
    out.psd.push_back(factor * acc[k] * dt / (w2 * segments));
  }
  return out;
}

ModelChange model_change(const Case& base, const Case& c) {
  ModelChange mc;
  JsonView m0 = base.json["model"], m1 = c.json["model"];
  auto a = m0["total_mass_kg"].number(), b = m1["total_mass_kg"].number();
  if (a && b) {
    mc.added_mass_kg = *b - *a;
    if (*a > 0) mc.mass_ratio = *b / *a;
  }
  // Per section group, the sums of EA and EI_y over its sections (a group whose sections
  // are renamed, like a slab that becomes a composite deck, still compares), and for a
  // group the baseline lacks, the properties of its first section.
  struct Group {
    std::string name;
    double ea0 = 0, ei0 = 0, ea1 = 0, ei1 = 0, ea_first = 0, ei_first = 0, m_first = 0;
    bool in_base = false, in_case = false;
  };
  std::vector<Group> groups;
  auto group_of = [&](const std::string& g) -> Group& {
    for (auto& x : groups)
      if (x.name == g) return x;
    groups.push_back({g});
    return groups.back();
  };
  auto collect = [&](const JsonView& model, bool is_case) {
    for (std::size_t i = 0; i < model["sections"].size(); ++i) {
      JsonView s = model["sections"].at(i);
      const std::string g = s["group"].text().empty() ? s["name"].text() : s["group"].text();
      Group& x = group_of(g);
      const double ea = s["EA_N"].number().value_or(0), ei = s["EIy_N_m2"].number().value_or(0);
      if (is_case) {
        if (!x.in_case) {
          x.ea_first = ea;
          x.ei_first = ei;
          x.m_first = s["mass_per_length_kg_m"].number().value_or(0);
        }
        x.in_case = true;
        x.ea1 += ea;
        x.ei1 += ei;
      } else {
        x.in_base = true;
        x.ea0 += ea;
        x.ei0 += ei;
      }
    }
  };
  collect(m0, false);
  collect(m1, true);
  std::vector<std::string> parts;
  std::vector<std::pair<std::string, std::string>> changed;  // ratio text, group names
  for (const auto& g : groups) {
    if (g.in_case && !g.in_base) {
      parts.push_back(fmt::format("adds <code>{}</code> (EA {} N, EI<sub>y</sub> {} N m², {} kg/m)",
                                  esc(g.name), num(g.ea_first), num(g.ei_first), num(g.m_first)));
      continue;
    }
    if (g.in_base && !g.in_case) {
      parts.push_back(fmt::format("replaces <code>{}</code>", esc(g.name)));
      continue;
    }
    if (g.ea0 <= 0 || g.ei0 <= 0) continue;
    const double re = g.ei1 / g.ei0, ra = g.ea1 / g.ea0;
    if (std::abs(re - 1) < 1e-6 && std::abs(ra - 1) < 1e-6) continue;
    const std::string ratio = fmt::format("EI<sub>y</sub> ×{}, EA ×{}", num(re), num(ra));
    auto it = std::find_if(changed.begin(), changed.end(),
                           [&](const auto& c) { return c.first == ratio; });
    if (it == changed.end())
      changed.push_back({ratio, "<code>" + esc(g.name) + "</code>"});
    else
      it->second += ", <code>" + esc(g.name) + "</code>";
  }
  for (const auto& [ratio, names] : changed) parts.push_back(names + " " + ratio);
  for (std::size_t i = 0; i < parts.size() && i < 3; ++i)
    mc.stiffness_html += (i ? "; " : "") + parts[i];
  if (parts.size() > 3) mc.stiffness_html += fmt::format("; and {} more", parts.size() - 3);
  return mc;
}

}  // namespace vbi::report
