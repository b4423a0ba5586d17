#include "mesh_builder.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace vbi::render {
namespace {

std::uint32_t push(Mesh& mesh, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                   const Colour& c) {
  MeshVertex v{};
  v.position[0] = static_cast<float>(p.x());
  v.position[1] = static_cast<float>(p.y());
  v.position[2] = static_cast<float>(p.z());
  v.normal[0] = static_cast<float>(n.x());
  v.normal[1] = static_cast<float>(n.y());
  v.normal[2] = static_cast<float>(n.z());
  for (int k = 0; k < 4; ++k) v.colour[k] = c[static_cast<std::size_t>(k)];
  mesh.vertices.push_back(v);
  return static_cast<std::uint32_t>(mesh.vertices.size() - 1);
}

void triangle(Mesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

}  // namespace

Profile circle_profile(double radius, int sides, const Eigen::Vector2d& centre) {
  Profile p;
  for (int k = 0; k < sides; ++k) {
    const double a0 = 2 * std::numbers::pi * k / sides, a1 = 2 * std::numbers::pi * (k + 1) / sides;
    const Eigen::Vector2d n0(std::cos(a0), std::sin(a0)), n1(std::cos(a1), std::sin(a1));
    p.segments.push_back({centre + radius * n0, centre + radius * n1, n0, n1});
  }
  p.round = true;
  p.centre = centre;
  return p;
}

Profile rectangle_profile(double width, double height, const Eigen::Vector2d& c) {
  const double hy = 0.5 * width, hz = 0.5 * height;
  const Eigen::Vector2d p0 = c + Eigen::Vector2d(hy, -hz), p1 = c + Eigen::Vector2d(hy, hz),
                        p2 = c + Eigen::Vector2d(-hy, hz), p3 = c + Eigen::Vector2d(-hy, -hz);
  Profile p;
  p.segments.push_back({p0, p1, {1, 0}, {1, 0}});
  p.segments.push_back({p1, p2, {0, 1}, {0, 1}});
  p.segments.push_back({p2, p3, {-1, 0}, {-1, 0}});
  p.segments.push_back({p3, p0, {0, -1}, {0, -1}});
  return p;
}

void add_sweep(Mesh& mesh, const std::vector<Eigen::Vector3d>& centres,
               const std::vector<Eigen::Vector3d>& ys, const std::vector<Eigen::Vector3d>& zs,
               const Profile& profile, const Colour& colour, bool cap_start, bool cap_end,
               const std::vector<double>* turns) {
  const std::size_t rings = centres.size();
  if (rings < 2 || profile.segments.empty()) return;
  const auto segs = profile.segments.size();
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  const bool turning = turns != nullptr && profile.round && turns->size() == rings;
  // A profile point (or, with `normal`, direction) at ring r, turned there if asked.
  auto local = [&](std::size_t r, const Eigen::Vector2d& q, bool normal) -> Eigen::Vector2d {
    if (!turning) return q;
    const Eigen::Rotation2Dd turn((*turns)[r]);
    return normal ? Eigen::Vector2d(turn * q)
                  : Eigen::Vector2d(profile.centre + turn * (q - profile.centre));
  };
  auto at = [&](std::size_t r, const Eigen::Vector2d& q) {
    const Eigen::Vector2d p = local(r, q, false);
    return Eigen::Vector3d(centres[r] + p.x() * ys[r] + p.y() * zs[r]);
  };
  auto direction = [&](std::size_t r, const Eigen::Vector2d& n) {
    const Eigen::Vector2d d = local(r, n, true);
    return Eigen::Vector3d(d.x() * ys[r] + d.y() * zs[r]);
  };
  for (std::size_t r = 0; r < rings; ++r) {
    for (const auto& s : profile.segments) {
      push(mesh, at(r, s.a), direction(r, s.normal_a), colour);
      push(mesh, at(r, s.b), direction(r, s.normal_b), colour);
    }
  }
  // Triangles run counter-clockwise seen from outside (the engine culls back faces of
  // solids). A counter-clockwise profile swept along +t faces outward when (y, z, t) is a
  // right-handed frame, y x z . t > 0; for a left-handed one every triangle is flipped.
  const bool flip = ys[0].cross(zs[0]).dot(centres[1] - centres[0]) < 0;
  auto face = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (flip)
      triangle(mesh, a, c, b);
    else
      triangle(mesh, a, b, c);
  };
  for (std::size_t r = 0; r + 1 < rings; ++r) {
    for (std::size_t s = 0; s < segs; ++s) {
      const auto a = static_cast<std::uint32_t>(base + 2 * (r * segs + s));
      const auto b = static_cast<std::uint32_t>(base + 2 * ((r + 1) * segs + s));
      face(a, a + 1, b + 1);
      face(a, b + 1, b);
    }
  }
  for (std::size_t end = 0; end < 2; ++end) {
    if (!(end == 0 ? cap_start : cap_end)) continue;
    const std::size_t r = end == 0 ? 0 : rings - 1;
    const std::size_t r_other = end == 0 ? 1 : rings - 2;
    const Eigen::Vector3d normal = (centres[r] - centres[r_other]).normalized();
    Eigen::Vector2d mid = Eigen::Vector2d::Zero();
    for (const auto& s : profile.segments) mid += s.a;
    mid /= static_cast<double>(segs);
    const auto centre = push(mesh, at(r, mid), normal, colour);
    for (const auto& s : profile.segments) {
      const auto a = push(mesh, at(r, s.a), normal, colour);
      const auto b = push(mesh, at(r, s.b), normal, colour);
      // The fan (centre, a, b) turns about +t: outward at the last ring, inward at the first.
      if (end == 0)
        face(centre, b, a);
      else
        face(centre, a, b);
    }
  }
}

void add_grid(Mesh& mesh, int rows, int cols, const std::vector<Eigen::Vector3d>& positions,
              const std::vector<Colour>& colours) {
  if (rows < 2 || cols < 2) return;
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  auto p = [&](int r, int c) { return positions[static_cast<std::size_t>(r * cols + c)]; };
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Eigen::Vector3d dr = p(std::min(r + 1, rows - 1), c) - p(std::max(r - 1, 0), c);
      const Eigen::Vector3d dc = p(r, std::min(c + 1, cols - 1)) - p(r, std::max(c - 1, 0));
      Eigen::Vector3d n = dr.cross(dc);
      if (n.norm() < 1e-12) n = Eigen::Vector3d::UnitZ();
      n.normalize();
      if (n.z() < 0) n = -n;
      push(mesh, p(r, c), n, colours[static_cast<std::size_t>(r * cols + c)]);
    }
  }
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c + 1 < cols; ++c) {
      const auto a = static_cast<std::uint32_t>(base + r * cols + c);
      const auto b = static_cast<std::uint32_t>(a + cols);
      triangle(mesh, a, a + 1, b + 1);
      triangle(mesh, a, b + 1, b);
    }
  }
}

void add_quad(Mesh& mesh, const std::array<Eigen::Vector3d, 4>& q, const Colour& colour) {
  Eigen::Vector3d n = (q[1] - q[0]).cross(q[3] - q[0]);
  if (n.norm() < 1e-12) n = Eigen::Vector3d::UnitZ();
  n.normalize();
  const auto a = push(mesh, q[0], n, colour);
  push(mesh, q[1], n, colour);
  push(mesh, q[2], n, colour);
  push(mesh, q[3], n, colour);
  triangle(mesh, a, a + 1, a + 2);
  triangle(mesh, a, a + 2, a + 3);
}

}  // namespace vbi::render
