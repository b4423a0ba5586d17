#pragma once
// Private: triangle-mesh builders for swept sections (tubes, boxes), caps and grids.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "vbi/render/engine.h"

namespace vbi::render {

/// sRGB albedo and specular weight (0..1).
using Colour = std::array<float, 4>;

/// A closed convex cross-section outline as segments, each with its own end
/// normals (shared for smooth tubes, per face for boxes). Coordinates (y, z) in m.
struct Profile {
  struct Segment {
    Eigen::Vector2d a, b;
    Eigen::Vector2d normal_a, normal_b;
  };
  std::vector<Segment> segments;
  /// A polygon around a circle (circle_profile): its centre, about which add_sweep may
  /// turn it ring by ring.
  bool round = false;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
};
Profile circle_profile(double radius, int sides,
                       const Eigen::Vector2d& centre = Eigen::Vector2d::Zero());
Profile rectangle_profile(double width, double height,
                          const Eigen::Vector2d& centre = Eigen::Vector2d::Zero());

/// Sweeps `profile` along a polyline with a section frame (y, z unit vectors) at
/// each point; optional flat caps at the first and last point. With `turns` (rad, one
/// per point), a round profile is turned about its centre by that angle at each point.
void add_sweep(Mesh& mesh, const std::vector<Eigen::Vector3d>& centres,
               const std::vector<Eigen::Vector3d>& ys, const std::vector<Eigen::Vector3d>& zs,
               const Profile& profile, const Colour& colour, bool cap_start, bool cap_end,
               const std::vector<double>* turns = nullptr);
inline void add_sweep(Mesh& mesh, const std::vector<Eigen::Vector3d>& centres,
                      const std::vector<Eigen::Vector3d>& ys,
                      const std::vector<Eigen::Vector3d>& zs, const Profile& profile,
                      const Colour& colour, bool caps) {
  add_sweep(mesh, centres, ys, zs, profile, colour, caps, caps);
}

/// A rows x cols grid surface (row-major positions and colours) with normals from
/// the grid's own slopes.
void add_grid(Mesh& mesh, int rows, int cols, const std::vector<Eigen::Vector3d>& positions,
              const std::vector<Colour>& colours);

/// A flat quad (corners in order) with one normal.
void add_quad(Mesh& mesh, const std::array<Eigen::Vector3d, 4>& corners, const Colour& colour);

}  // namespace vbi::render
