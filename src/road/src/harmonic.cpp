#include <fmt/format.h>

#include <cassert>
#include <cmath>
#include <numbers>

#include "vbi/core/error.h"
#include "vbi/road/profile.h"

namespace vbi::road {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kN0 = 0.1;  // cycles/m, ISO 8608 reference spatial frequency

[[noreturn]] void bad(const char* field, const std::string& message) {
  throw InputError(fmt::format("roughness.{}: {}", field, message));
}

void validate(const RoughnessSpec& s) {
  if (!std::isfinite(s.gd_n0) || s.gd_n0 < 0.0)
    bad("gd_n0", fmt::format("must be >= 0 m^3, got {}", s.gd_n0));
  if (!std::isfinite(s.waviness) || s.waviness < 0.0 || s.waviness > 10.0)
    bad("waviness", fmt::format("must be in [0, 10], got {}", s.waviness));
  if (!std::isfinite(s.n1) || s.n1 <= 0.0)
    bad("n1", fmt::format("must be > 0 cycles/m, got {}", s.n1));
  if (!std::isfinite(s.n2) || s.n2 <= s.n1)
    bad("n2", fmt::format("must be > n1 = {} cycles/m, got {}", s.n1, s.n2));
  if (s.harmonics < 1 || s.harmonics > 1000000)
    bad("harmonics", fmt::format("must be in [1, 1000000], got {}", s.harmonics));
  if (!std::isfinite(s.track_coherence) || s.track_coherence < 0.0 || s.track_coherence > 1.0)
    bad("track_coherence", fmt::format("must be in [0, 1], got {}", s.track_coherence));
}

// Uniform on [0, 2 pi) straight from the 32-bit engine output: std::uniform_real_distribution
// is implementation-defined, which would make a seed give different roads on different
// standard libraries.
double draw_phase(std::mt19937& gen) {
  return kTwoPi * (static_cast<double>(gen()) / 4294967296.0);
}

double sinc(double u) { return std::abs(u) < 1e-8 ? 1.0 - u * u / 6.0 : std::sin(u) / u; }

}  // namespace

HarmonicProfile::HarmonicProfile(const RoughnessSpec& spec) : spec_(spec) {
  validate(spec_);
  const auto n = static_cast<std::size_t>(spec_.harmonics);
  const double dn = (spec_.n2 - spec_.n1) / spec_.harmonics;  // paper Eq. 43
  // a_k^2 = 2 G_d dn makes sum a_k^2 / 2 = sum G_d dn, the one-sided PSD integral
  // (ISO 8608 Annex; verification-cases.md). The paper's Eq. 41 prints 4 G_d dn.
  const double factor = spec_.convention == AmplitudeConvention::kPaper ? 4.0 : 2.0;
  n_.resize(n);
  amp_.resize(n);
  phase_left_.resize(n);
  phase_right_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    n_[k] = spec_.n1 + (static_cast<double>(k) + 0.5) * dn;  // paper Eq. 42
    amp_[k] = std::sqrt(factor * psd(n_[k]) * dn);           // paper Eq. 41
  }
  std::mt19937 gen(spec_.seed);
  for (auto& p : phase_left_) p = draw_phase(gen);
  for (auto& p : phase_right_) p = draw_phase(gen);
  // weight_left_[track] multiplies the phase set shared by both tracks,
  // weight_right_[track] the independent one: right = c L + sqrt(1 - c^2) R keeps
  // the PSD of each track and gives the tracks a correlation c.
  const double c = spec_.track_coherence;
  weight_left_ = {1.0, c};
  weight_right_ = {0.0, std::sqrt(std::max(0.0, 1.0 - c * c))};
}

std::complex<double> HarmonicProfile::amplitude(std::size_t k, int track) const {
  const auto t = static_cast<std::size_t>(track != 0);
  return amp_[k] * (weight_left_[t] * std::polar(1.0, phase_left_[k]) +
                    weight_right_[t] * std::polar(1.0, phase_right_[k]));
}

double HarmonicProfile::psd(double n) const {
  // paper Eq. 39, ISO 8608 Eq. (5)
  return spec_.gd_n0 * std::pow(n / kN0, -spec_.waviness);
}

double HarmonicProfile::height(double station, int track) const {
  assert(track == 0 || track == 1);
  const auto t = static_cast<std::size_t>(track);
  double h = 0.0;
  for (std::size_t k = 0; k < n_.size(); ++k) {
    const double arg = kTwoPi * n_[k] * station;
    double v = weight_left_[t] * std::cos(arg + phase_left_[k]);
    if (weight_right_[t] != 0.0) v += weight_right_[t] * std::cos(arg + phase_right_[k]);
    h += amp_[k] * v;
  }
  return h;
}

double HarmonicProfile::slope(double station, int track) const {
  assert(track == 0 || track == 1);
  const auto t = static_cast<std::size_t>(track);
  double s = 0.0;
  for (std::size_t k = 0; k < n_.size(); ++k) {
    const double w = kTwoPi * n_[k];
    const double arg = w * station;
    double v = weight_left_[t] * std::sin(arg + phase_left_[k]);
    if (weight_right_[t] != 0.0) v += weight_right_[t] * std::sin(arg + phase_right_[k]);
    s -= amp_[k] * w * v;
  }
  return s;
}

double HarmonicProfile::mean_height(double station, int track, double length) const {
  assert(track == 0 || track == 1);
  assert(length >= 0.0);
  const auto t = static_cast<std::size_t>(track);
  // (1/P) int_{x-P/2}^{x+P/2} cos(2 pi n s + phi) ds = cos(2 pi n x + phi) sinc(pi n P)
  double h = 0.0;
  for (std::size_t k = 0; k < n_.size(); ++k) {
    const double arg = kTwoPi * n_[k] * station;
    double v = weight_left_[t] * std::cos(arg + phase_left_[k]);
    if (weight_right_[t] != 0.0) v += weight_right_[t] * std::cos(arg + phase_right_[k]);
    h += amp_[k] * sinc(std::numbers::pi * n_[k] * length) * v;
  }
  return h;
}

}  // namespace vbi::road
