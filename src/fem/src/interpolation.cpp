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
  return BeamInterpolator(model, beam).at(xi);
}

BeamInterpolator::BeamInterpolator(const Model& model, int beam) {
  check(model, beam, 0.0);
  const Beam& b = model.beams[static_cast<size_t>(beam)];
  const detail::BeamFrame frame = detail::beam_frame(model, b);
  const Section& s = model.sections[static_cast<size_t>(b.section)];
  phi_ = detail::shear_parameters(b, s, frame.length);
  length_ = frame.length;
  node_i_ = b.node_i;
  node_j_ = b.node_j;
  // Same chain as the element matrices: node DOFs -> local end DOFs -> releases
  // condensed -> shape functions -> back to global axes. Without moment releases the
  // release map is the identity, so it (and the stiffness it condenses with) is skipped:
  // the vehicle's deck points are interpolated thousands of times per run.
  chain_ = detail::node_to_local(frame, b);
  constexpr DofMask kMoments = (1u << kRx) | (1u << kRy) | (1u << kRz);
  if (((b.release_i | b.release_j) & kMoments) != 0) {
    const detail::Matrix12 kl = detail::local_stiffness(s, frame.length, phi_);
    chain_ = (detail::release_map(kl, b.release_i, b.release_j) * chain_).eval();
  }
  to_global_.setZero();
  to_global_.topLeftCorner<3, 3>() = frame.R.transpose();
  to_global_.bottomRightCorner<3, 3>() = frame.R.transpose();
}

PointInterpolation BeamInterpolator::at(double xi) const {
  if (!(xi >= 0.0 && xi <= 1.0))
    throw InputError(SourceLocation{}, "beam",
                     fmt::format("position xi = {} is outside [0, 1]", xi));
  // Coefficient-wise products: at 6 x 12 x 12 the blocked matrix-product kernel's packing
  // costs more than the arithmetic.
  const detail::Matrix6x12 shape = detail::local_shape(length_, phi_, xi);
  const detail::Matrix6x12 w = to_global_.lazyProduct(shape).lazyProduct(chain_);

  PointInterpolation p;
  for (auto& component : p.component) component.reserve(12);  // one allocation each
  const double scale = w.cwiseAbs().maxCoeff();
  for (int c = 0; c < 6; ++c)
    for (int k = 0; k < 12; ++k) {
      const double v = w(c, k);
      if (std::abs(v) <= 1e-15 * scale) continue;  // round-off of exact zeros
      const int node = k < 6 ? node_i_ : node_j_;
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
