#include "vbi/render/camera.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "vbi/core/error.h"
#include "vbi/core/text.h"
#include "vbi/render/settings.h"

namespace vbi::render {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Vector3d direction_from(double azimuth_deg, double elevation_deg) {
  // Azimuth measured from -Y (looking at the bridge's right side) towards -X.
  const double a = azimuth_deg * kDeg, e = elevation_deg * kDeg;
  return Eigen::Vector3d(-std::sin(a) * std::cos(e), -std::cos(a) * std::cos(e), std::sin(e));
}

/// Distance from `target` along `to_eye` at which every corner of the box fits in
/// the view with `margin` (fraction of the half field kept free).
double fit_distance(const SceneExtent& ext, const Eigen::Vector3d& target,
                    const Eigen::Vector3d& to_eye, double fov_y_deg, double aspect, double margin) {
  const Eigen::Vector3d forward = -to_eye.normalized();
  Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ());
  if (right.norm() < 1e-6) right = Eigen::Vector3d::UnitX();
  right.normalize();
  const Eigen::Vector3d up = right.cross(forward);
  const double ty = std::tan(0.5 * fov_y_deg * kDeg) * (1 - margin);
  const double tx = ty * aspect;
  double d = 1e-3;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? ext.max.x() : ext.min.x(),
                                 (i & 2) ? ext.max.y() : ext.min.y(),
                                 (i & 4) ? ext.max.z() : ext.min.z());
    const Eigen::Vector3d p = corner - target;
    const double depth_offset = p.dot(forward);
    d = std::max(d, std::abs(p.dot(right)) / tx - depth_offset);
    d = std::max(d, std::abs(p.dot(up)) / ty - depth_offset);
  }
  return d;
}

void set_clip_planes(Camera& c, const SceneExtent& ext) {
  const double size = std::max((ext.max - ext.min).norm(), 1.0);
  const double d = (c.eye - c.target).norm();
  c.near_m = std::max(0.05, 0.01 * std::min(d, size));
  // The water plane reaches three model sizes out; keep all of it.
  c.far_m = d + 8 * size;
}

}  // namespace

Eigen::Matrix4d Camera::view() const {
  // Right-handed look-at (as gluLookAt, OpenGL Programming Guide appendix).
  const Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d s = f.cross(up);
  if (s.norm() < 1e-9) s = f.cross(Eigen::Vector3d::UnitY());
  s.normalize();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d Camera::projection(double aspect) const {
  // Perspective projection as gluPerspective (OpenGL Programming Guide appendix).
  const double f = 1.0 / std::tan(0.5 * fov_y_deg * kDeg);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_m + near_m) / (near_m - far_m);
  m(2, 3) = 2 * far_m * near_m / (near_m - far_m);
  m(3, 2) = -1;
  return m;
}

const std::vector<std::string>& known_cameras() {
  static const std::vector<std::string> names{"elevation", "three-quarter", "follow",
                                              "tracking",  "deck-close-up", "truck-close-up"};
  return names;
}

Camera make_camera(const std::string& preset, const SceneExtent& ext, double aspect,
                   std::optional<Eigen::Vector3d> focus, int direction) {
  Camera c;
  const Eigen::Vector3d centre = 0.5 * (ext.min + ext.max);
  const double deck_length = std::max(ext.deck_x_end - ext.deck_x_start, 1.0);
  const Eigen::Vector3d deck_middle(0.5 * (ext.deck_x_start + ext.deck_x_end), ext.deck_y,
                                    ext.deck_z);
  const double dir = direction < 0 ? -1.0 : 1.0;
  if (preset == "elevation") {
    c.fov_y_deg = 20;
    c.target = centre;
    const Eigen::Vector3d to_eye = direction_from(0, 4);
    const double d = fit_distance(ext, c.target, to_eye, c.fov_y_deg, aspect, 0.06);
    c.eye = c.target + to_eye * d;
    // A long, low bridge leaves free height: lower it in the frame, away from the
    // overlays along the top edge, without cropping it.
    const double visible_half = d * std::tan(0.5 * c.fov_y_deg * kDeg);
    const double free = 0.94 * visible_half - 0.5 * (ext.max.z() - ext.min.z());
    const Eigen::Vector3d lift(0, 0, std::clamp(free, 0.0, 0.3 * visible_half));
    c.target += lift;
    c.eye += lift;
  } else if (preset == "three-quarter") {
    // The wide shot: framed on the structure above the water. The piers' feet and the
    // water add nothing, so the fitted box stops a little under the deck, and a low
    // elevation keeps the long bridge wide in the frame instead of showing the river.
    c.fov_y_deg = 24;
    SceneExtent box = ext;
    box.min.z() =
        std::max(ext.min.z(), ext.deck_z - 0.25 * std::max(ext.max.z() - ext.deck_z, 1.0));
    c.target = 0.5 * (box.min + box.max);
    const Eigen::Vector3d to_eye = direction_from(24, 13);
    c.eye = c.target + to_eye * fit_distance(box, c.target, to_eye, c.fov_y_deg, aspect, 0.03);
  } else if (preset == "follow") {
    // Behind and to the right of the first vehicle, looking ahead of it; scaled by
    // the deck width so small test models and real bridges are both framed.
    c.fov_y_deg = 45;
    const Eigen::Vector3d base =
        focus.value_or(Eigen::Vector3d(ext.deck_x_start, ext.deck_y, ext.deck_z));
    const double s = std::clamp(2.2 * ext.deck_width, 8.0, 40.0);
    c.target = base + Eigen::Vector3d(dir * 0.8 * s, 0, 0.05 * s);
    c.eye = base + Eigen::Vector3d(-dir * 1.0 * s, -dir * 0.65 * s, 0.4 * s);
  } else if (preset == "tracking") {
    // Beside vehicles[0], level with its roof and a little ahead, moving with it: the
    // truck, the deck around it and the members overhead, at a size that shows the body.
    c.fov_y_deg = 32;
    const Eigen::Vector3d base =
        focus.value_or(Eigen::Vector3d(ext.deck_x_start, ext.deck_y, ext.deck_z));
    const double s = std::clamp(3.0 * ext.deck_width, 12.0, 45.0);
    c.target = base + Eigen::Vector3d(-dir * 3.0 + dir * 0.15 * s, 0, 0.08 * s);
    c.eye = base + Eigen::Vector3d(-dir * 3.0 - dir * 0.25 * s, -dir * 1.0 * s, 0.3 * s);
  } else if (preset == "truck-close-up") {
    // A low rear three-quarter view of vehicles[0] for the picture-in-picture, from
    // inside the deck edge so the suspenders never stand between camera and truck:
    // body, axles and tyres fill the frame, and the amplified bounce and pitch show.
    c.fov_y_deg = 34;
    const Eigen::Vector3d base =
        focus.value_or(Eigen::Vector3d(ext.deck_x_start, ext.deck_y, ext.deck_z));
    c.target = base + Eigen::Vector3d(-dir * 4.0, 0, 1.3);
    const double edge = ext.deck_y - dir * 0.5 * ext.deck_width;  // the side the camera is on
    const double lateral = std::clamp(std::abs(base.y() - edge) - 0.8, 3.0, 12.0);
    c.eye = c.target + Eigen::Vector3d(-dir * 11.0, -dir * lateral, 1.8);
  } else if (preset == "deck-close-up") {
    c.fov_y_deg = 35;
    c.target = focus ? Eigen::Vector3d(focus->x(), ext.deck_y, ext.deck_z) : deck_middle;
    const double s = std::clamp(std::max(3.0 * ext.deck_width, 0.12 * deck_length), 10.0, 80.0);
    c.eye = c.target + Eigen::Vector3d(-0.55 * s, -0.9 * s, 0.5 * s);
  } else {
    std::string known;
    for (const auto& n : known_cameras()) known += (known.empty() ? "" : ", ") + n;
    const auto hint = closest_match(preset, known_cameras());
    throw InputError(fmt::format("unknown camera preset '{}'{}; known presets: {}", preset,
                                 hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint),
                                 known));
  }
  set_clip_planes(c, ext);
  return c;
}

Camera camera_on_path(const std::vector<CameraKey>& keys, double time_s, const SceneExtent& ext,
                      double aspect, std::optional<Eigen::Vector3d> focus, int direction) {
  if (keys.empty()) throw InputError("render.camera_path: no key frames");
  auto at_key = [&](const CameraKey& k) {
    Camera c;
    if (!k.preset.empty()) {
      c = make_camera(k.preset, ext, aspect, focus, direction);
    } else {
      c.eye = k.eye.value_or(Eigen::Vector3d(0, -10, 0));
      c.target = k.target.value_or(Eigen::Vector3d::Zero());
    }
    if (k.fov_y_deg > 0) c.fov_y_deg = k.fov_y_deg;
    return c;
  };
  std::size_t j = 0;
  while (j + 1 < keys.size() && keys[j + 1].time_s <= time_s) ++j;
  Camera c = at_key(keys[j]);
  if (j + 1 < keys.size() && time_s > keys[j].time_s) {
    const Camera b = at_key(keys[j + 1]);
    const double u =
        std::clamp((time_s - keys[j].time_s) / (keys[j + 1].time_s - keys[j].time_s), 0.0, 1.0);
    const double w = u * u * (3 - 2 * u);  // smoothstep: no jerk at the keys
    c.eye = (1 - w) * c.eye + w * b.eye;
    c.target = (1 - w) * c.target + w * b.target;
    c.fov_y_deg = (1 - w) * c.fov_y_deg + w * b.fov_y_deg;
  }
  set_clip_planes(c, ext);
  return c;
}

}  // namespace vbi::render
