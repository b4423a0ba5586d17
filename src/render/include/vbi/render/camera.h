#pragma once
// Camera presets framing a bridge: a side elevation, a three-quarter view, a view
// following the first vehicle, and a close-up of the deck.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "vbi/render/settings.h"

namespace vbi::render {

struct Camera {
  Eigen::Vector3d eye = Eigen::Vector3d(0, -10, 0);  ///< m, global
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< m, global point looked at
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double fov_y_deg = 35;  ///< vertical field of view, degrees, 1..120
  double near_m = 0.1;    ///< m, > 0
  double far_m = 1000;    ///< m, > near_m

  Eigen::Matrix4d view() const;
  Eigen::Matrix4d projection(double aspect) const;
};

/// What the presets frame: the structure's bounding box and the deck.
struct SceneExtent {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  ///< m, global
  Eigen::Vector3d max = Eigen::Vector3d::Zero();  ///< m, global
  double deck_x_start = 0, deck_x_end = 0;        ///< m
  double deck_y = 0;                              ///< m, lateral centre of the deck
  double deck_z = 0;                              ///< m, mean road surface height
  double deck_width = 0;                          ///< m
};

/// A preset camera (see known_cameras()). `focus` is the followed vehicle's
/// reference point (for "follow" and "deck-close-up"); without one both look at the
/// middle of the deck. Throws vbi::InputError listing the presets for an unknown name.
Camera make_camera(const std::string& preset, const SceneExtent& extent, double aspect,
                   std::optional<Eigen::Vector3d> focus, int direction = 1);

/// The camera of a key-frame path at `time_s` (before the first key: the first; after
/// the last: the last). Throws vbi::InputError for an empty path or an unknown preset.
Camera camera_on_path(const std::vector<CameraKey>& keys, double time_s, const SceneExtent& extent,
                      double aspect, std::optional<Eigen::Vector3d> focus, int direction = 1);

}  // namespace vbi::render
