#pragma once
// The road as a function of station and wheel track (0 left, 1 right). The station
// is the global X of the contact point (m), the coordinate the deck and the
// vehicles use, not a distance from the start of the approach. Heights in m, upward
// positive.
#include <complex>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace vbi::road {

class Profile {
 public:
  virtual ~Profile() = default;
  virtual double height(double station, int track) const = 0;
  /// d height / d station (1); used for the tyre damper's rate term.
  virtual double slope(double station, int track) const = 0;
  /// Mean height over [station - length/2, station + length/2] (m); length >= 0 (m).
  /// The default integrates height() numerically; profiles override it exactly.
  virtual double mean_height(double station, int track, double length) const;
};

/// ISO 8608 (= GB/T 7031) road classes A..H and the displacement PSD G_d(n).
enum class Level { kLower, kGeometricMean, kUpper };
/// G_d(n0) in m^3 for a class letter 'A'..'H'; throws vbi::InputError otherwise.
double iso8608_gd_n0(char road_class, Level level);

enum class AmplitudeConvention {
  kIso,    ///< a_k^2 = 2 G_d(n_k) dn: the profile variance equals the one-sided PSD integral
  kPaper,  ///< a_k^2 = 4 G_d(n_k) dn, as printed in the paper (Eq. 41): doubles the variance
};

struct RoughnessSpec {
  double gd_n0 = 64e-6;   ///< m^3, at n0 = 0.1 cycles/m
  double waviness = 2.0;  ///< w in G_d(n) = G_d(n0) (n/n0)^-w
  double n1 = 0.011;      ///< cycles/m, lower band edge, > 0
  double n2 = 2.83;       ///< cycles/m, upper band edge, > n1
  int harmonics = 1000;   ///< N >= 1
  unsigned seed = 1;
  AmplitudeConvention convention = AmplitudeConvention::kIso;
  /// Coherence of the two tracks: 1 identical, 0 independent, in between partially coherent
  /// (right = c * left + sqrt(1 - c^2) * independent, the same PSD).
  double track_coherence = 1.0;
};

/// Harmonic superposition (paper Eqs. 40-43).
class HarmonicProfile : public Profile {
 public:
  /// Throws vbi::InputError naming the field ("roughness.n2: ...") for an invalid spec.
  explicit HarmonicProfile(const RoughnessSpec& spec);
  double height(double station, int track) const override;
  double slope(double station, int track) const override;
  /// Exact window mean: each harmonic is scaled by sinc(pi n_k length).
  double mean_height(double station, int track, double length) const override;
  /// One-sided PSD the profile was made from (m^3).
  double psd(double n) const;
  const RoughnessSpec& spec() const { return spec_; }
  /// Spatial frequency of harmonic k (cycles/m): n1 + (k + 1/2) dn.
  double frequency(std::size_t k) const { return n_[k]; }
  /// Complex amplitude of harmonic k on a track: height = Re sum_k A_k exp(2 pi i n_k x).
  std::complex<double> amplitude(std::size_t k, int track) const;

 private:
  RoughnessSpec spec_;
  std::vector<double> n_, amp_, phase_left_, phase_right_, weight_left_, weight_right_;
};

/// Discrete features: expansion joints, steps, bumps (the "bumping effect").
/// kStep: height jumps by `height` at `station` and stays (length unused).
/// kCosineBump: h/2 (1 - cos(2 pi (x - station)/length)) on [station, station + length].
/// kRamp: rises linearly by `height` over [station, station + length], then stays.
enum class FeatureShape { kStep, kCosineBump, kRamp };
struct Feature {
  double station = 0.0;  ///< m, start of the feature
  double length = 0.0;   ///< m, > 0 for bumps and ramps
  double height = 0.0;   ///< m, may be negative (a dip)
  FeatureShape shape = FeatureShape::kCosineBump;
};

/// Samples at fixed spacing from a CSV (station, left, right) file.
class TabulatedProfile : public Profile {
 public:
  /// Stations strictly ascending (m), at least two; heights in m. Outside the table
  /// the end heights hold (a level road). Throws vbi::InputError.
  TabulatedProfile(std::vector<double> station, std::vector<double> left,
                   std::vector<double> right);
  double height(double station, int track) const override;
  double slope(double station, int track) const override;
  /// Exact mean of the piecewise-linear profile over the window.
  double mean_height(double station, int track, double length) const override;
  double first_station() const { return s_.front(); }  ///< m
  double last_station() const { return s_.back(); }    ///< m

 private:
  double primitive(double station, int track) const;  ///< integral of height from s_[0] (m^2)
  std::vector<double> s_, left_, right_;
  std::vector<double> cum_left_, cum_right_;  ///< m^2, integral of height up to each station
};
/// Reads "station_m,left_m,right_m" (header row, ascending stations); throws InputError.
std::unique_ptr<TabulatedProfile> read_profile_csv(const std::string& path);

/// Height (m) and primitive (integral from -infinity, m^2) of one feature.
double feature_height(const Feature& f, double station);
double feature_slope(const Feature& f, double station);
double feature_primitive(const Feature& f, double station);

/// Sum of a roughness profile (optional), features, with an optional tyre-patch
/// moving average of length `patch_length` (m, 0 = point contact).
class RoadSurface : public Profile {
 public:
  /// Throws vbi::InputError for a bad feature ("features[2]: ...") or patch length.
  RoadSurface(std::shared_ptr<const Profile> roughness, std::vector<Feature> features,
              double patch_length);
  double patch_length() const { return patch_; }  ///< m
  double height(double station, int track) const override;
  double slope(double station, int track) const override;

 private:
  double raw_height(double station, int track) const;
  std::shared_ptr<const Profile> roughness_;
  std::vector<Feature> features_;
  double patch_;
};

}  // namespace vbi::road
