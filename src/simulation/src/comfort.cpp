#include "vbi/simulation/comfort.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unsupported/Eigen/FFT>

namespace vbi::simulation::comfort {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Second-order section 1 + s/(Q w) + (s/w)^2 at s (w in rad/s).
std::complex<double> quadratic(std::complex<double> s, double f_hz, double q) {
  const double w = kTwoPi * f_hz;
  return 1.0 + s / (q * w) + (s / w) * (s / w);
}

}  // namespace

// ISO 2631-1:1997 Annex A, Table A.2 parameters (Hz): band limiting f1 = 0.4 (high
// pass), f2 = 100 (low pass), both Butterworth (Q = 1/sqrt 2); a-v transition f3, f4,
// Q4; upward step f5, Q5, f6, Q6 (W_k only). W_k: f3 = f4 = 12.5, Q4 = 0.63,
// f5 = 2.37, Q5 = 0.91, f6 = 3.35, Q6 = 0.91. W_d: f3 = f4 = 2.0, Q4 = 0.63, no step.
// The step is written as the ratio of the two quadratics in s (leading coefficient 1),
// so its gain rises from (f5/f6)^2 at low to 1 at high frequency: that is the form whose
// magnitude reproduces the tabulated W_k (Table 3: 0.482 at 1 Hz, 1.036 at 8 Hz).
std::complex<double> weighting_response(Weighting w, double f_hz) {
  const std::complex<double> s(0.0, kTwoPi * f_hz);
  const double q1 = 1.0 / std::numbers::sqrt2;
  const double w1 = kTwoPi * 0.4, w2 = kTwoPi * 100.0;
  const std::complex<double> high = (s * s) / (s * s + s * w1 / q1 + w1 * w1);
  const std::complex<double> low = (w2 * w2) / (s * s + s * w2 / q1 + w2 * w2);
  const bool k = w == Weighting::kWk;
  const double f34 = k ? 12.5 : 2.0, q4 = 0.63;
  const std::complex<double> transition = (1.0 + s / (kTwoPi * f34)) / quadratic(s, f34, q4);
  std::complex<double> step = 1.0;
  if (k) {
    const double f5 = 2.37, q5 = 0.91, f6 = 3.35, q6 = 0.91;
    step = quadratic(s, f5, q5) / quadratic(s, f6, q6) * ((f5 / f6) * (f5 / f6));
  }
  return high * low * transition * step;
}

std::vector<double> weigh(Weighting w, const std::vector<double>& a, double dt_s) {
  const std::size_t n = a.size();
  if (n == 0 || !(dt_s > 0)) return {};
  // Zero padding to at least twice the length keeps the circular convolution of the FFT
  // from wrapping the filter's response to the end of the record back to its start.
  std::size_t m = 1;
  while (m < 2 * n) m <<= 1;
  // A real transform (half spectrum: the input is real, so X(-f) = conj X(f)): half the
  // work and memory of the complex one, the same filter up to round-off.
  std::vector<double> x(m, 0.0), y;
  for (std::size_t i = 0; i < n; ++i) x[i] = std::isfinite(a[i]) ? a[i] : 0.0;
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<std::complex<double>> X;
  fft.fwd(X, x);  // bins 0 .. m/2
  const double df = 1.0 / (static_cast<double>(m) * dt_s);
  for (std::size_t k = 0; k <= m / 2; ++k)
    X[k] *= weighting_response(w, static_cast<double>(k) * df);
  // Eigen's inverse divides by m; the DC and Nyquist bins count by their real parts, as the
  // real part of the complex inverse did.
  fft.inv(y, X, static_cast<Eigen::Index>(m));
  y.resize(n);
  return y;
}

double max_running_rms(const std::vector<double>& a, double dt_s, double window_s) {
  if (a.empty() || !(dt_s > 0)) return 0;
  const std::size_t win =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(window_s / dt_s)), 1, a.size());
  // Running sum of squares: one pass, O(n).
  double sum = 0, best = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sum += a[i] * a[i];
    if (i >= win) sum -= a[i - win] * a[i - win];
    if (i + 1 >= win) best = std::max(best, sum);
  }
  return std::sqrt(std::max(best, 0.0) / static_cast<double>(win));
}

Exposure exposure(const std::vector<double>& a, double dt_s) {
  Exposure e;
  if (a.empty() || !(dt_s > 0)) return e;
  double s2 = 0, s4 = 0;
  for (double v : a) {
    s2 += v * v;
    s4 += v * v * v * v;
    e.peak_m_s2 = std::max(e.peak_m_s2, std::abs(v));
  }
  e.duration_s = dt_s * static_cast<double>(a.size());
  e.rms_m_s2 = std::sqrt(s2 / static_cast<double>(a.size()));
  e.vdv_m_s175 = std::pow(s4 * dt_s, 0.25);
  e.mtvv_m_s2 = max_running_rms(a, dt_s, 1.0);
  e.crest_factor = e.rms_m_s2 > 0 ? e.peak_m_s2 / e.rms_m_s2 : 0;
  return e;
}

// ISO 2631-1:1997 Annex C.2.3 "Comfort reactions to vibration environments" (public
// transport): the overlapping ranges of a_w in m/s^2 as the standard lists them.
Reaction iso2631_reaction(double aw) {
  struct Range {
    double lo, hi;
    const char* text;
  };
  static constexpr Range kRanges[] = {
      {0.0, 0.315, "not uncomfortable"},  {0.315, 0.63, "a little uncomfortable"},
      {0.5, 1.0, "fairly uncomfortable"}, {0.8, 1.6, "uncomfortable"},
      {1.25, 2.5, "very uncomfortable"},  {2.0, 1e300, "extremely uncomfortable"}};
  Reaction r;
  for (int i = 0; i < 6; ++i) {
    const auto& k = kRanges[i];
    if (aw < k.lo || aw >= k.hi) continue;
    r.text += (r.text.empty() ? "" : " to ") + std::string(k.text);
    r.severity = i;
  }
  return r;
}

// Setra/AFGC (2006), "Footbridges: assessment of vibrational behaviour of footbridges
// under pedestrian loading", Table 2 (vertical): range 1 maximum comfort < 0.5 m/s^2,
// range 2 mean 0.5-1, range 3 minimum 1-2.5, range 4 unacceptable > 2.5.
int setra_vertical_range(double peak) {
  if (peak < 0.5) return 1;
  if (peak < 1.0) return 2;
  if (peak < 2.5) return 3;
  return 4;
}

nlohmann::json comfort_json(const History& h) {
  using nlohmann::json;
  if (h.rows.size() < 64 || h.columns.empty() || h.columns.front() != "t_s") return nullptr;
  const double dt = (h.rows.back()[0] - h.rows.front()[0]) / static_cast<double>(h.rows.size() - 1);
  if (!(dt > 0)) return nullptr;
  auto column = [&](std::size_t c) {
    std::vector<double> v;
    v.reserve(h.rows.size());
    for (const auto& row : h.rows) v.push_back(row[c]);
    return v;
  };
  auto ends_with = [](const std::string& s, const std::string& tail) {
    return s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
  };
  json driver = json::array(), deck = json::object();
  for (std::size_t c = 1; c < h.columns.size(); ++c) {
    const std::string& name = h.columns[c];
    if (ends_with(name, ".body_a_m_s2")) {
      const Exposure e = exposure(weigh(Weighting::kWk, column(c), dt), dt);
      const Reaction r = iso2631_reaction(e.rms_m_s2);
      driver.push_back({{"vehicle", name.substr(0, name.size() - 12)},
                        {"channel", name},
                        {"position", "body centre of mass (seat assumed there)"},
                        {"weighting", "W_k"},
                        {"axis", "z"},
                        {"duration_s", e.duration_s},
                        {"weighted_rms_m_s2", e.rms_m_s2},
                        {"mtvv_m_s2", e.mtvv_m_s2},
                        {"vdv_m_s1_75", e.vdv_m_s175},
                        {"crest_factor", e.crest_factor},
                        {"reaction", r.text},
                        {"severity", r.severity}});
    } else if (ends_with(name, ".a_m_s2") && name.find(".body_") == std::string::npos) {
      const std::vector<double> a = column(c);
      const Exposure e = exposure(a, dt);
      const int range = setra_vertical_range(e.peak_m_s2);
      static constexpr const char* kRange[] = {"", "maximum comfort", "mean comfort",
                                               "minimum comfort", "unacceptable"};
      deck[name.substr(0, name.size() - 7)] = {
          {"peak_m_s2", e.peak_m_s2}, {"rms_1s_max_m_s2", e.mtvv_m_s2},
          {"en1990_limit_m_s2", 0.7}, {"en1990_ok", e.peak_m_s2 <= 0.7},
          {"setra_range", range},     {"setra_comfort", kRange[range]}};
    }
  }
  return {{"driver", driver},
          {"deck", deck},
          {"sources",
           {{"driver", "ISO 2631-1:1997, W_k weighting (Annex A), comfort reactions (Annex C.2.3)"},
            {"deck",
             "EN 1990:2002 Annex A2, A2.4.3.2 (0.7 m/s\u00b2 vertical); Setra (2006) "
             "footbridge guide, vertical comfort ranges"}}}};
}

}  // namespace vbi::simulation::comfort
