#include "vbi/fem/interpolation.h"

#include <fmt/format.h>

#include "element.h"
#include "vbi/core/error.h"

namespace vbi::fem {
namespace {

void check(const Model& model, int beam, double xi) {
  if (beam < 0 || beam >= static_cast<int>(model.beams.size()))
    throw InputError(
        SourceLocation{}, "beam",
        fmt::format("beam {} does not exist (the model has {} beams)", beam, model.beams.size()));
  if (!(xi >= 0.0 && xi <= 1.0))
    throw InputError(SourceLocation{}, fmt::format("beams[{}]", beam),
                     fmt::format("position xi = {} is outside [0, 1]", xi));
}

}  // namespace

PointInterpolation beam_point_interpolation(const Model& model, int beam, double xi) {
  check(model, beam, xi);
  const Beam& b = model.beams[static_cast<size_t>(beam)];
  const detail::BeamFrame frame = detail::beam_frame(model, b);
  const Section& s = model.sections[static_cast<size_t>(b.section)];
  const Eigen::Vector2d phi = detail::shear_parameters(b, s, frame.length);
  // Same chain as the element matrices: node DOFs -> local end DOFs -> releases
  // condensed -> shape functions -> back to global axes. Without moment releases the
  // release map is the identity, so it (and the stiffness it condenses with) is skipped:
  // the vehicle's deck points are interpolated thousands of times per run.
  detail::Matrix12 chain = detail::node_to_local(frame, b);
  constexpr DofMask kMoments = (1u << kRx) | (1u << kRy) | (1u << kRz);
  if (((b.release_i | b.release_j) & kMoments) != 0) {
    const detail::Matrix12 kl = detail::local_stiffness(s, frame.length, phi);
    chain = (detail::release_map(kl, b.release_i, b.release_j) * chain).eval();
  }
  Eigen::Matrix<double, 6, 6> to_global = Eigen::Matrix<double, 6, 6>::Zero();
  to_global.topLeftCorner<3, 3>() = frame.R.transpose();
  to_global.bottomRightCorner<3, 3>() = frame.R.transpose();
  // Coefficient-wise products: at 6 x 12 x 12 the blocked matrix-product kernel's packing
  // costs more than the arithmetic.
  const detail::Matrix6x12 shape = detail::local_shape(frame.length, phi, xi);
  const detail::Matrix6x12 w = to_global.lazyProduct(shape).lazyProduct(chain);

  PointInterpolation p;
  for (auto& component : p.component) component.reserve(12);  // one allocation each
  const double scale = w.cwiseAbs().maxCoeff();
  for (int c = 0; c < 6; ++c)
    for (int k = 0; k < 12; ++k) {
      const double v = w(c, k);
      if (std::abs(v) <= 1e-15 * scale) continue;  // round-off of exact zeros
      const int node = k < 6 ? b.node_i : b.node_j;
      p.component[static_cast<size_t>(c)].emplace_back(kDofsPerNode * node + k % 6, v);
    }
  return p;
}

double apply(const DofWeights& w, const Eigen::VectorXd& full) {
  double s = 0.0;
  for (auto [i, v] : w) s += v * full[i];
  return s;
}

Eigen::Vector3d beam_point(const Model& model, int beam, double xi) {
  check(model, beam, xi);
  const detail::BeamFrame f = detail::beam_frame(model, model.beams[static_cast<size_t>(beam)]);
  return f.end_i + xi * (f.end_j - f.end_i);
}

}  // namespace vbi::fem
