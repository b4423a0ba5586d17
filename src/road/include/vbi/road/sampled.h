#pragma once
// A smooth profile tabulated once at a fine spacing and read back by cubic Hermite
// interpolation of height and slope. A 1,000-harmonic roughness costs thousands of
// cosines per wheel per time step; the table costs a few per wheel, and for the
// ISO 8608 band (shortest wavelength 0.35 m) a 2 cm spacing keeps the error far below
// a micrometre. Only for smooth profiles: steps and bumps stay exact in RoadSurface.
#include <memory>
#include <vector>

#include "vbi/road/profile.h"

namespace vbi::road {

class SampledProfile : public Profile {
 public:
  /// Tabulates `source` on [x0, x1] (m, x1 > x0) at `spacing` (m, > 0). Outside the
  /// range the source itself answers.
  SampledProfile(std::shared_ptr<const Profile> source, double x0, double x1, double spacing);
  /// A table made elsewhere: heights h[t][i] (m) and slopes s[t][i] at x0 + i spacing.
  SampledProfile(std::shared_ptr<const Profile> source, double x0, double spacing,
                 std::vector<double> h[2], std::vector<double> s[2]);
  double x0() const { return x0_; }       ///< m
  double spacing() const { return dx_; }  ///< m
  std::size_t samples() const { return n_; }
  double height(double station, int track) const override;
  double slope(double station, int track) const override;
  double mean_height(double station, int track, double length) const override;

 private:
  std::shared_ptr<const Profile> source_;
  double x0_, dx_;
  std::size_t n_;
  std::vector<double> h_[2], s_[2];
};

/// Tabulates a harmonic roughness on [x0, x1] by inverse FFTs instead of summing
/// every harmonic at every sample. The harmonics are equally spaced (n_k = n1 +
/// (k + 1/2) dn), so on the grid x_j = x0 + j dx with dx = 1 / (M dn) the sum is
/// exp(2 pi i n_c x_j) times an M-point inverse DFT of A_k exp(2 pi i n_k x0)
/// (n_c = n1 + dn / 2): exact samples, to round-off, in O(M log M) per 1 / dn of
/// road. M is the power of two that makes dx <= max_spacing (m); heights and slopes
/// (the DFT of 2 pi i n_k A_k) are both exact at the nodes, read between them by
/// cubic Hermite interpolation.
std::shared_ptr<const SampledProfile> tabulate_by_fft(std::shared_ptr<const HarmonicProfile> source,
                                                      double x0, double x1, double max_spacing);

}  // namespace vbi::road
