#include "vbi/render/colour_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace vbi::render {
namespace {

using Vec3 = std::array<double, 3>;
constexpr double kPi = std::numbers::pi;
// D65 reference white (CIE 15:2004, 2 degree observer), used with the sRGB primaries.
constexpr Vec3 kWhite{0.95047, 1.0, 1.08883};

// sRGB transfer function and primaries: IEC 61966-2-1:1999, equations (5)-(7).
double to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double to_srgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}
Vec3 srgb_to_xyz(const Rgb& s) {
  const double r = to_linear(s[0]), g = to_linear(s[1]), b = to_linear(s[2]);
  return {0.4124 * r + 0.3576 * g + 0.1805 * b, 0.2126 * r + 0.7152 * g + 0.0722 * b,
          0.0193 * r + 0.1192 * g + 0.9505 * b};
}
Rgb xyz_to_srgb(const Vec3& v) {
  const double r = 3.2406 * v[0] - 1.5372 * v[1] - 0.4986 * v[2];
  const double g = -0.9689 * v[0] + 1.8758 * v[1] + 0.0415 * v[2];
  const double b = 0.0557 * v[0] - 0.2040 * v[1] + 1.0570 * v[2];
  return {to_srgb(r), to_srgb(g), to_srgb(b)};
}
// CIE 1976 L*a*b* (CIE 15:2004, section 8.2.1).
double lab_f(double t) {
  constexpr double d = 6.0 / 29.0;
  return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
}
double lab_f_inv(double t) {
  constexpr double d = 6.0 / 29.0;
  return t > d ? t * t * t : 3 * d * d * (t - 4.0 / 29.0);
}
Vec3 xyz_to_lab(const Vec3& v) {
  const double fx = lab_f(v[0] / kWhite[0]), fy = lab_f(v[1] / kWhite[1]),
               fz = lab_f(v[2] / kWhite[2]);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}
Vec3 lab_to_xyz(const Vec3& lab) {
  const double fy = (lab[0] + 16) / 116;
  return {kWhite[0] * lab_f_inv(fy + lab[1] / 500), kWhite[1] * lab_f_inv(fy),
          kWhite[2] * lab_f_inv(fy - lab[2] / 200)};
}
// Moreland (2009) section 4: Msh is the polar form of Lab (magnitude, saturation, hue).
Vec3 lab_to_msh(const Vec3& lab) {
  const double m = std::sqrt(lab[0] * lab[0] + lab[1] * lab[1] + lab[2] * lab[2]);
  return {m, m > 0 ? std::acos(std::clamp(lab[0] / m, -1.0, 1.0)) : 0.0,
          std::atan2(lab[2], lab[1])};
}
Vec3 msh_to_lab(const Vec3& msh) {
  return {msh[0] * std::cos(msh[1]), msh[0] * std::sin(msh[1]) * std::cos(msh[2]),
          msh[0] * std::sin(msh[1]) * std::sin(msh[2])};
}
// Moreland (2009), "AdjustHue": spin the hue of an unsaturated endpoint so the
// interpolation towards it does not pass through a perceptual hue jump.
double adjust_hue(const Vec3& saturated, double m_unsaturated) {
  if (saturated[0] >= m_unsaturated) return saturated[2];
  const double spin = saturated[1] *
                      std::sqrt(m_unsaturated * m_unsaturated - saturated[0] * saturated[0]) /
                      (saturated[0] * std::sin(saturated[1]));
  return saturated[2] > -kPi / 3 ? saturated[2] + spin : saturated[2] - spin;
}

Rgb interpolate_msh(const Rgb& c1, const Rgb& c2, double t) {
  Vec3 a = lab_to_msh(xyz_to_lab(srgb_to_xyz(c1)));
  Vec3 b = lab_to_msh(xyz_to_lab(srgb_to_xyz(c2)));
  // Distinct saturated endpoints pass through an unsaturated white of magnitude
  // at least 88 (Moreland's choice, section 4).
  if (a[1] > 0.05 && b[1] > 0.05 && std::abs(a[2] - b[2]) > kPi / 3) {
    const double mid = std::max({a[0], b[0], 88.0});
    if (t < 0.5) {
      b = {mid, 0, 0};
      t = 2 * t;
    } else {
      a = {mid, 0, 0};
      t = 2 * t - 1;
    }
  }
  if (a[1] < 0.05 && b[1] > 0.05)
    a[2] = adjust_hue(b, a[0]);
  else if (b[1] < 0.05 && a[1] > 0.05)
    b[2] = adjust_hue(a, b[0]);
  const Vec3 m{(1 - t) * a[0] + t * b[0], (1 - t) * a[1] + t * b[1], (1 - t) * a[2] + t * b[2]};
  return xyz_to_srgb(lab_to_xyz(msh_to_lab(m)));
}

// Moreland (2009), table 1 endpoints of the cool-warm map (sRGB 59,76,192 and 180,4,38).
constexpr Rgb kCool{59.0 / 255, 76.0 / 255, 192.0 / 255};
constexpr Rgb kWarm{180.0 / 255, 4.0 / 255, 38.0 / 255};

}  // namespace

Rgb cool_warm(double t) {
  if (!(t >= 0)) t = 0;  // also catches NaN
  t = std::min(t, 1.0);
  return interpolate_msh(kCool, kWarm, t);
}

Rgb diverging_colour(double value, double range) {
  // Every deck point of every frame takes a colour: the map is tabulated once at 1,024
  // steps (the white centre, where the Msh path turns, is a knot) and interpolated
  // linearly; within 1e-4 of cool_warm(), under 3 % of one 8-bit step (test_colour_map).
  constexpr int kSteps = 1024;
  static const std::vector<Rgb> table = [] {
    std::vector<Rgb> t(kSteps + 1);
    for (int k = 0; k <= kSteps; ++k)
      t[static_cast<std::size_t>(k)] = cool_warm(double(k) / kSteps);
    return t;
  }();
  double t = range > 0 ? 0.5 + 0.5 * value / range : 0.5;
  if (!(t >= 0)) t = 0;  // also catches NaN
  t = std::min(t, 1.0) * kSteps;
  const int k = std::min(static_cast<int>(t), kSteps - 1);
  const double w = t - k;
  const Rgb& a = table[static_cast<std::size_t>(k)];
  const Rgb& b = table[static_cast<std::size_t>(k) + 1];
  return {a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2])};
}

double lightness(const Rgb& srgb) { return xyz_to_lab(srgb_to_xyz(srgb))[0]; }

}  // namespace vbi::render
