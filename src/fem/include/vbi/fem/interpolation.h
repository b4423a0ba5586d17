#pragma once
// Displacement at a point inside a member, through the element's own shape
// functions (Hermite cubics for bending, linear for axial and twist). Used for
// wheel contact, probes and drawing the deformed shape.
#include <Eigen/Core>
#include <array>
#include <utility>
#include <vector>

#include "vbi/fem/model.h"

namespace vbi::fem {

/// Sparse row over full DOFs: (full DOF index, weight).
using DofWeights = std::vector<std::pair<int, double>>;

/// Weights of the global displacement components (X, Y, Z) and rotations (RX, RY,
/// RZ) at parameter xi in [0, 1] along beam `beam` (from the flexible end i to j).
struct PointInterpolation {
  std::array<DofWeights, 6> component;
};
PointInterpolation beam_point_interpolation(const Model& model, int beam, double xi);

/// beam_point_interpolation for one beam at many points: the part that does not depend
/// on xi (frame, condensed releases, node-to-local map) is made once. at(xi) equals
/// beam_point_interpolation(model, beam, xi) bit for bit (the same operations).
class BeamInterpolator {
 public:
  BeamInterpolator(const Model& model, int beam);
  PointInterpolation at(double xi) const;

 private:
  int node_i_ = -1, node_j_ = -1;
  double length_ = 0;
  Eigen::Vector2d phi_ = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 6, 6> to_global_;
  Eigen::Matrix<double, 12, 12> chain_;
};

/// Applies weights to a full displacement vector. Call it qualified (fem::apply): an
/// unqualified call with non-const arguments finds std::apply through ADL.
double apply(const DofWeights& w, const Eigen::VectorXd& full);

/// Position (m, global) of parameter xi along a beam's flexible part.
Eigen::Vector3d beam_point(const Model& model, int beam, double xi);

}  // namespace vbi::fem
