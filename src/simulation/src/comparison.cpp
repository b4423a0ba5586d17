#include "vbi/simulation/comparison.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>

#include "dft.h"

namespace vbi::simulation::comparison {

using nlohmann::json;

double reduction(double value, double base) {
  return 100.0 * (1.0 - std::abs(value) / std::abs(base));
}

SampleStats sample_stats(const std::vector<double>& v) {
  SampleStats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
    s.stderr_of_mean = s.std / std::sqrt(static_cast<double>(v.size()));
  }
  return s;
}

namespace {

// Global arch and deck modes of long-span arches lie below 2-3 Hz, the deck's local
// modes between cross beams well above 5 Hz: bands that separate the two.
constexpr double kBandEdgesHz[] = {0.0, 2.0, 5.0, 10.0, 20.0};

std::string band_name(const AccelerationBands& b, std::size_t i) {
  if (i + 1 >= b.edges_hz.size()) return fmt::format("above {:g} Hz", b.edges_hz[i]);
  return fmt::format("{:g}-{:g} Hz", b.edges_hz[i], b.edges_hz[i + 1]);
}

const CaseOutcome* find_case(const std::vector<CaseOutcome>& outcomes, const std::string& name) {
  for (const auto& c : outcomes)
    if (c.spec->name == name) return &c;
  return nullptr;
}

/// The retained mode nearest to f, as "mode k at g Hz (direction)".
std::string nearest_mode(const CaseOutcome& c, double f) {
  const auto& modes = c.prepared->modes();
  const int used = std::min<int>(c.prepared->modes_used(), static_cast<int>(modes.omega.size()));
  int best = -1;
  for (int i = 0; i < used; ++i)
    if (best < 0 || std::abs(modes.frequency_hz[i] - f) < std::abs(modes.frequency_hz[best] - f))
      best = i;
  if (best < 0) return "no retained mode";
  return fmt::format("mode {} at {:.2f} Hz ({})", best + 1, modes.frequency_hz[best],
                     modes.dominant_direction[static_cast<std::size_t>(best)]);
}

// Whether a departure from the paper's reduction of one response (`key`: "velocity" or
// "acceleration") survives the road realisations.
std::string realisation_verdict(const CaseOutcome& c, const CaseOutcome& base,
                                const std::string& probe, const char* key, const char* response,
                                double vbi_red, double paper_red) {
  std::string s = fmt::format(
      "{}, {}: in the primary realisation vbi's peak {} by {:.1f} % where the paper's {} by "
      "{:.1f} %.",
      response, c.spec->label, vbi_red >= 0 ? "falls" : "rises", std::abs(vbi_red),
      paper_red >= 0 ? "falls" : "rises", std::abs(paper_red));
  const json paired = paired_reductions(c, base, probe);
  if (paired.is_null()) return s;
  const json& a = paired[key];
  const double m = a["mean"], se = a["stderr"], sd = a["std"];
  const int n = a["count"];
  std::string verdict;
  if (std::abs(m) < 2.0 * se)
    verdict = fmt::format(
        "so over the roughness the variant does not change the peak {} by more than the scatter "
        "between realisations",
        key);
  else if (m < 0)
    verdict = fmt::format("so the variant raises the peak {}", key);
  else
    verdict = fmt::format("a reduction {} than the paper's", m < paper_red ? "smaller" : "larger");
  s += fmt::format(
      " Paired seed by seed over {} road realisations, the reduction is {:.1f} \u00b1 {:.1f} % "
      "(mean \u00b1 standard error; the seeds scatter by {:.1f} %), {}.",
      n, m, se, sd, verdict);
  return s;
}

// Why the variant's peak acceleration departs from the paper's reduction: first whether
// the departure survives the road realisations, then where in frequency it sits.
std::string acceleration_explanation(const CaseOutcome& c, const CaseOutcome& base,
                                     const std::string& probe, double vbi_red, double paper_red) {
  std::string s =
      realisation_verdict(c, base, probe, "acceleration", "Acceleration", vbi_red, paper_red);
  const auto bb = acceleration_bands(base.realisations.front().history, probe);
  const auto bc = acceleration_bands(c.realisations.front().history, probe);
  if (bb.empty() || bc.empty() || bb.rms_total_m_s2 <= 0) return s;
  // Below 2 Hz the global arch-deck modes, above it the local ones: how each part moves.
  auto above = [](const AccelerationBands& x) {
    double ms = 0;
    for (std::size_t i = 1; i < x.rms_m_s2.size(); ++i) ms += x.rms_m_s2[i] * x.rms_m_s2[i];
    return std::sqrt(ms);
  };
  auto change = [](double now, double was) { return 100.0 * (now / was - 1.0); };
  std::size_t dom = 1;
  for (std::size_t i = 2; i < bb.rms_m_s2.size(); ++i)
    if (bb.rms_m_s2[i] > bb.rms_m_s2[dom]) dom = i;
  auto share = [&](double rms) {
    return 100.0 * rms * rms / (bb.rms_total_m_s2 * bb.rms_total_m_s2);
  };
  const double low_change = change(bc.rms_m_s2[0], bb.rms_m_s2[0]);
  const double high_change = change(above(bc), above(bb));
  s += fmt::format(
      " In the baseline ({}), {:.0f} % of the acceleration's mean square at {} lies below 2 Hz "
      "(the lowest, global modes, periodogram peak at {:.2f} Hz) and {:.0f} % above, most of it in "
      "{} (peak at {:.2f} Hz). "
      "The variant changes the RMS below 2 Hz by {:+.1f} % and above 2 Hz by {:+.1f} %.",
      base.spec->label, share(bb.rms_m_s2[0]), probe, bb.peak_hz[0], share(above(bb)),
      band_name(bb, dom), bb.peak_hz[dom], low_change, high_change);
  // The band whose RMS grows most, with the variant's mode beside its peak.
  std::size_t worst = 0;
  for (std::size_t i = 1; i < bc.rms_m_s2.size(); ++i)
    if (bc.rms_m_s2[i] / bb.rms_m_s2[i] > bc.rms_m_s2[worst] / bb.rms_m_s2[worst]) worst = i;
  if (bc.rms_m_s2[worst] > bb.rms_m_s2[worst])
    s += fmt::format(
        " It grows most in {} ({:+.1f} %), peaking at {:.2f} Hz next to the variant's {}.",
        band_name(bc, worst), change(bc.rms_m_s2[worst], bb.rms_m_s2[worst]), bc.peak_hz[worst],
        nearest_mode(c, bc.peak_hz[worst]));
  const auto& mb = base.realisations.front().probes.at(probe);
  const auto& mc = c.realisations.front().probes.at(probe);
  if (std::isfinite(mc.deflection_static_min_m) && std::isfinite(mb.deflection_static_min_m)) {
    const double static_red = reduction(mc.deflection_static_min_m, mb.deflection_static_min_m);
    const double high_share = share(above(bb));
    if (static_red > vbi_red + 5.0 && high_change > low_change + 10.0 && high_share > 50.0)
      s += fmt::format(
          " Its quasi-static deflection falls by {:.1f} %: the stiffness it adds lowers the "
          "global response, not the response above 2 Hz, which holds {:.0f} % of the "
          "acceleration's mean square.",
          static_red, high_share);
  }
  return s;
}

}  // namespace

AccelerationBands acceleration_bands(const History& history, const std::string& probe) {
  AccelerationBands out;
  const auto& cols = history.columns;
  const auto col = std::find(cols.begin(), cols.end(), probe + ".a_m_s2");
  if (cols.empty() || cols.front() != "t_s" || col == cols.end() || history.rows.size() < 64)
    return out;
  const auto k_col = static_cast<std::size_t>(col - cols.begin());
  const std::size_t n = history.rows.size();
  const double dt = (history.rows.back()[0] - history.rows.front()[0]) / static_cast<double>(n - 1);
  if (!(dt > 0)) return out;
  std::vector<double> a(n);
  for (std::size_t i = 0; i < n; ++i) a[i] = history.rows[i][k_col];
  const std::vector<std::complex<double>> X = detail::dft(a);
  out.edges_hz.assign(std::begin(kBandEdgesHz), std::end(kBandEdgesHz));
  const std::size_t bands = out.edges_hz.size();
  std::vector<double> ms(bands, 0.0), peak(bands, -1.0);
  out.peak_hz.assign(bands, 0.0);
  const double nn = static_cast<double>(n);
  double total = 0;
  // Parseval: mean(a^2) = sum_k |X_k|^2 / N^2 over all k; fold the negative frequencies.
  for (std::size_t k = 0; k <= n / 2; ++k) {
    const bool paired_bin = k != 0 && !(n % 2 == 0 && k == n / 2);
    const double p = std::norm(X[k]) / (nn * nn) * (paired_bin ? 2.0 : 1.0);
    const double f = static_cast<double>(k) / (nn * dt);
    std::size_t b = bands - 1;
    while (b > 0 && f < out.edges_hz[b]) --b;
    ms[b] += p;
    total += p;
    if (p > peak[b]) {
      peak[b] = p;
      out.peak_hz[b] = f;
    }
  }
  for (double m : ms) out.rms_m_s2.push_back(std::sqrt(m));
  out.rms_total_m_s2 = std::sqrt(total);
  return out;
}

json bands_json(const AccelerationBands& b) {
  if (b.empty()) return nullptr;
  json bands = json::array();
  for (std::size_t i = 0; i < b.rms_m_s2.size(); ++i) {
    json lo = b.edges_hz[i];
    json hi = i + 1 < b.edges_hz.size() ? json(b.edges_hz[i + 1]) : json(nullptr);
    bands.push_back({{"from_hz", lo},
                     {"to_hz", hi},
                     {"rms_m_s2", b.rms_m_s2[i]},
                     {"mean_square_share",
                      b.rms_total_m_s2 > 0
                          ? b.rms_m_s2[i] * b.rms_m_s2[i] / (b.rms_total_m_s2 * b.rms_total_m_s2)
                          : 0.0},
                     {"peak_hz", b.peak_hz[i]}});
  }
  return {{"rms_m_s2", b.rms_total_m_s2}, {"bands", bands}};
}

json paired_reductions(const CaseOutcome& c, const CaseOutcome& base, const std::string& probe) {
  std::vector<double> w, v, a;
  for (const auto& r : c.realisations) {
    auto it = std::find_if(base.realisations.begin(), base.realisations.end(),
                           [&](const RealisationResult& b) { return b.seed == r.seed; });
    if (it == base.realisations.end()) continue;
    auto pc = r.probes.find(probe);
    auto pb = it->probes.find(probe);
    if (pc == r.probes.end() || pb == it->probes.end()) continue;
    w.push_back(reduction(pc->second.deflection_min_m, pb->second.deflection_min_m));
    v.push_back(reduction(pc->second.velocity_absmax_m_s, pb->second.velocity_absmax_m_s));
    a.push_back(
        reduction(pc->second.acceleration_absmax_m_s2, pb->second.acceleration_absmax_m_s2));
  }
  if (w.size() < 2) return nullptr;
  auto entry = [](const std::vector<double>& x) {
    const SampleStats s = sample_stats(x);
    return json{{"mean", s.mean}, {"std", s.std}, {"stderr", s.stderr_of_mean}, {"count", s.count}};
  };
  return {{"deflection", entry(w)}, {"velocity", entry(v)}, {"acceleration", entry(a)}};
}

std::vector<std::string> paper_explanations(const StudySpec& study,
                                            const std::vector<CaseOutcome>& outcomes) {
  std::vector<std::string> out;
  const CaseOutcome* base = find_case(outcomes, study.baseline);
  auto pv = study.paper_values.find(study.baseline);
  if (base == nullptr || pv == study.paper_values.end() || base->realisations.empty()) return out;
  const auto& probes = base->realisations.front().probes;
  if (probes.empty()) return out;
  const auto& [probe, m] = *probes.begin();
  double mass = 0;
  for (const auto& v : base->spec->vehicles)
    for (const auto& b : v.model.bodies) mass += b.mass;
  const double paper_w = pv->second.deflection_min_m;
  if (std::isfinite(m.daf) && m.daf > 0 && m.deflection_static_min_m < 0) {
    const double implied_static = paper_w / m.daf;
    out.push_back(fmt::format(
        "Deflection: vbi gives {:.3f} mm at {} against the paper's {:.3f} mm (a magnitude {:.0f} % "
        "{}). vbi's vehicles weigh {:.1f} t and deflect the original bridge {:.3f} mm "
        "quasi-statically (DAF {:.3f}). The paper does not give its truck's weight; with the same "
        "DAF its value implies a static deflection of {:.3f} mm, i.e. a truck of about {:.0f} t on "
        "vbi's model (the bridge is linear).",
        1e3 * m.deflection_min_m, probe, 1e3 * paper_w,
        100.0 * std::abs(std::abs(m.deflection_min_m) / std::abs(paper_w) - 1.0),
        std::abs(m.deflection_min_m) < std::abs(paper_w) ? "smaller" : "larger", mass / 1e3,
        1e3 * m.deflection_static_min_m, m.daf, 1e3 * implied_static,
        mass / 1e3 * implied_static / m.deflection_static_min_m));
  }
  const auto& modes = base->prepared->modes();
  const int used = base->prepared->modes_used();
  out.push_back(fmt::format(
      "Velocity and acceleration: vbi {:.4f} m/s and {:.3f} m/s^2 against the paper's {:.4f} m/s "
      "and {:.3f} m/s^2. Acceleration is carried by the higher modes: vbi keeps {} modes up to "
      "{:.1f} Hz with {} damping; the paper states neither its mode count nor its damping.",
      m.velocity_absmax_m_s, m.acceleration_absmax_m_s2, pv->second.velocity_absmax_m_s,
      pv->second.acceleration_absmax_m_s2, used, used > 0 ? modes.frequency_hz[used - 1] : 0.0,
      base->spec->analysis.damping.rayleigh_hz
          ? "Rayleigh"
          : fmt::format("{:g} %", 100 * base->spec->analysis.damping.ratio)));
  for (const auto& c : outcomes) {
    if (&c == base || c.realisations.empty()) continue;
    auto p = study.paper_values.find(c.spec->name);
    if (p == study.paper_values.end()) continue;
    const auto& cm = c.realisations.front().probes.at(probe);
    const double vbi_red = reduction(cm.deflection_min_m, m.deflection_min_m);
    const double paper_red = reduction(p->second.deflection_min_m, paper_w);
    if (std::abs(vbi_red - paper_red) >= 10.0) {
      const double static_red = reduction(cm.deflection_static_min_m, m.deflection_static_min_m);
      out.push_back(fmt::format(
          "{}: vbi reduces the deflection by {:.1f} % against the paper's {:.1f} %. The "
          "quasi-static deflection alone falls by {:.1f} % in vbi, so the difference lies in {} "
          "of the modelled variant (see the model assumptions).",
          c.spec->label, vbi_red, paper_red, static_red,
          std::abs(static_red - vbi_red) < 0.5 * std::abs(vbi_red - paper_red)
              ? "the static stiffness"
              : "the dynamics"));
    }
    const double vbi_red_v = reduction(cm.velocity_absmax_m_s, m.velocity_absmax_m_s);
    const double paper_red_v =
        reduction(p->second.velocity_absmax_m_s, pv->second.velocity_absmax_m_s);
    if ((vbi_red_v < 0) != (paper_red_v < 0) || std::abs(vbi_red_v - paper_red_v) >= 10.0)
      out.push_back(
          realisation_verdict(c, *base, probe, "velocity", "Velocity", vbi_red_v, paper_red_v));
    const double vbi_red_a = reduction(cm.acceleration_absmax_m_s2, m.acceleration_absmax_m_s2);
    const double paper_red_a =
        reduction(p->second.acceleration_absmax_m_s2, pv->second.acceleration_absmax_m_s2);
    const bool opposite = (vbi_red_a < 0) != (paper_red_a < 0);
    if (opposite || std::abs(vbi_red_a - paper_red_a) >= 10.0)
      out.push_back(acceleration_explanation(c, *base, probe, vbi_red_a, paper_red_a));
  }
  return out;
}

}  // namespace vbi::simulation::comparison
