#include "vbi/road/sampled.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "vbi/core/error.h"

namespace vbi::road {

SampledProfile::SampledProfile(std::shared_ptr<const Profile> source, double x0, double x1,
                               double spacing)
    : source_(std::move(source)), x0_(x0), dx_(spacing) {
  if (!source_ || !(x1 > x0) || !(spacing > 0)) throw Error("SampledProfile: bad range or spacing");
  n_ = static_cast<std::size_t>(std::ceil((x1 - x0) / spacing)) + 1;
  for (int t = 0; t < 2; ++t) {
    h_[t].resize(n_);
    s_[t].resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      double x = x0_ + dx_ * static_cast<double>(i);
      h_[t][i] = source_->height(x, t);
      s_[t][i] = source_->slope(x, t);
    }
  }
}

SampledProfile::SampledProfile(std::shared_ptr<const Profile> source, double x0, double spacing,
                               std::vector<double> h[2], std::vector<double> s[2])
    : source_(std::move(source)), x0_(x0), dx_(spacing), n_(h[0].size()) {
  if (!source_ || !(spacing > 0) || n_ < 2) throw Error("SampledProfile: bad table");
  for (int t = 0; t < 2; ++t) {
    if (h[t].size() != n_ || s[t].size() != n_) throw Error("SampledProfile: ragged table");
    h_[t] = std::move(h[t]);
    s_[t] = std::move(s[t]);
  }
}

namespace {

// In-place iterative radix-2 FFT with a positive exponent (inverse, unnormalised):
// a_j <- sum_k a_k exp(+2 pi i j k / n); n a power of two (Cooley & Tukey 1965).
void inverse_fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::size_t half = len / 2;
    for (std::size_t k = 0; k < half; ++k) {
      // Twiddles from polar() directly, not by repeated multiplication, so round-off
      // does not grow along the stage.
      const std::complex<double> w = std::polar(
          1.0, 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(len));
      for (std::size_t i = 0; i < n; i += len) {
        const auto u = a[i + k], v = a[i + k + half] * w;
        a[i + k] = u + v;
        a[i + k + half] = u - v;
      }
    }
  }
}

}  // namespace

std::shared_ptr<const SampledProfile> tabulate_by_fft(std::shared_ptr<const HarmonicProfile> source,
                                                      double x0, double x1, double max_spacing) {
  if (!source || !(x1 > x0) || !(max_spacing > 0)) throw Error("tabulate_by_fft: bad range");
  const RoughnessSpec& spec = source->spec();
  const auto harmonics = static_cast<std::size_t>(spec.harmonics);
  const double dn = (spec.n2 - spec.n1) / spec.harmonics;
  std::size_t m = 1;
  while (m < harmonics || 1.0 / (static_cast<double>(m) * dn) > max_spacing) m <<= 1;
  const double dx = 1.0 / (static_cast<double>(m) * dn);
  const double nc = spec.n1 + 0.5 * dn;
  const std::size_t count = static_cast<std::size_t>(std::ceil((x1 - x0) / dx)) + 1;
  std::vector<double> h[2], s[2];
  for (int t = 0; t < 2; ++t) {
    h[t].resize(count);
    s[t].resize(count);
  }
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  std::vector<std::complex<double>> bh(m), bs(m);
  // Blocks of m samples, each one period 1 / dn of the DFT, until the range is covered.
  for (std::size_t start = 0; start < count; start += m) {
    const double xb = x0 + static_cast<double>(start) * dx;
    for (int t = 0; t < 2; ++t) {
      std::fill(bh.begin(), bh.end(), 0.0);
      std::fill(bs.begin(), bs.end(), 0.0);
      for (std::size_t k = 0; k < harmonics; ++k) {
        const double n = source->frequency(k);
        // exp(2 pi i n_k xb), the phase is reduced first: n xb mod 1 keeps its digits.
        const double turns = n * xb - std::floor(n * xb);
        const std::complex<double> b = source->amplitude(k, t) * std::polar(1.0, kTwoPi * turns);
        bh[k] = b;
        bs[k] = std::complex<double>(0.0, kTwoPi * n) * b;
      }
      inverse_fft(bh);
      inverse_fft(bs);
      const std::size_t end = std::min(count, start + m);
      for (std::size_t j = 0; j < end - start; ++j) {
        double turns = nc * static_cast<double>(j) * dx;
        turns -= std::floor(turns);
        const std::complex<double> carrier = std::polar(1.0, kTwoPi * turns);
        h[t][start + j] = (carrier * bh[j]).real();
        s[t][start + j] = (carrier * bs[j]).real();
      }
    }
  }
  return std::make_shared<SampledProfile>(std::move(source), x0, dx, h, s);
}

double SampledProfile::height(double x, int track) const {
  double u = (x - x0_) / dx_;
  if (u < 0 || u >= static_cast<double>(n_ - 1)) return source_->height(x, track);
  auto i = static_cast<std::size_t>(u);
  double t = u - static_cast<double>(i), t2 = t * t, t3 = t2 * t;
  const auto &h = h_[track != 0], &s = s_[track != 0];
  // Cubic Hermite basis on [x_i, x_i+1] with end heights and slopes.
  return (2 * t3 - 3 * t2 + 1) * h[i] + (t3 - 2 * t2 + t) * dx_ * s[i] +
         (-2 * t3 + 3 * t2) * h[i + 1] + (t3 - t2) * dx_ * s[i + 1];
}

double SampledProfile::slope(double x, int track) const {
  double u = (x - x0_) / dx_;
  if (u < 0 || u >= static_cast<double>(n_ - 1)) return source_->slope(x, track);
  auto i = static_cast<std::size_t>(u);
  double t = u - static_cast<double>(i), t2 = t * t;
  const auto &h = h_[track != 0], &s = s_[track != 0];
  return ((6 * t2 - 6 * t) * h[i] + (-6 * t2 + 6 * t) * h[i + 1]) / dx_ +
         (3 * t2 - 4 * t + 1) * s[i] + (3 * t2 - 2 * t) * s[i + 1];
}

double SampledProfile::mean_height(double station, int track, double length) const {
  // The source knows its average exactly (harmonics: a sinc factor).
  return source_->mean_height(station, track, length);
}

}  // namespace vbi::road
