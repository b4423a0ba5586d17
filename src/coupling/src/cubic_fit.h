#pragma once
// Along one deck interval (the same beams under a point at fixed y) a point's DOF weights
// are the beams' cubic shape functions, so anything linear in them is one cubic in
// s = (x - x_lo) / (x_hi - x_lo). Both the tyre channels and the quasi-static influence line
// fit that cubic from four interior samples.
#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>

namespace vbi::coupling::cubic_fit {

// Interior sample points of an interval (in s): away from the ends, where the beam under a
// node is ambiguous, and well conditioned for a cubic.
inline constexpr double kSamples[4] = {0.125, 0.375, 0.625, 0.875};

/// (V^T)^-1 with V_kp = s_k^p: row k maps sample k's value to the monomial coefficients
/// (coefficient p of the cubic is sum_k values_k * to_monomial()(k, p)).
inline const Eigen::Matrix4d& to_monomial() {
  static const Eigen::Matrix4d m = [] {
    Eigen::Matrix4d Vt;
    for (int k = 0; k < 4; ++k)
      for (int p = 0; p < 4; ++p) Vt(p, k) = std::pow(kSamples[k], p);
    return Eigen::Matrix4d(Vt.inverse());
  }();
  return m;
}

}  // namespace vbi::coupling::cubic_fit
