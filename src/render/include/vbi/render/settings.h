#pragma once
// What the animation looks like: size, anti-aliasing, frame rate, camera, backend.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace vbi::render {

/// One key frame of a camera path: a preset evaluated at that instant (presets that
/// follow the vehicle move with it), or an explicit eye and target. Between keys the
/// eye, target and field of view are blended with a smoothstep (ease in and out).
struct CameraKey {
  double time_s = 0;   ///< s, simulation time of the key; keys strictly increasing
  std::string preset;  ///< one of known_cameras(), or empty with eye and target set
  std::optional<Eigen::Vector3d> eye, target;  ///< m, global (both or neither)
  double fov_y_deg = 0;                        ///< degrees, 1..120; 0 = the preset's
};

struct RenderSettings {
  int width = 1280;  ///< pixels, 16..8192
  int height = 720;  ///< pixels, 16..8192
  int msaa = 4;      ///< samples per pixel, 1 (off) .. the driver's maximum (llvmpipe: 4)
  double fps = 25;   ///< frames per second of the animation, > 0
  std::string camera = "three-quarter";  ///< one of known_cameras()
  double amplification = 0;              ///< deformation scale factor, > 0; 0 = automatic
  /// Scale of the vehicles' own motion (bounce, roll, pitch relative to the deck
  /// under them), > 0; 0 = the same factor as the bridge.
  double vehicle_amplification = 0;
  std::string backend = "osmesa";  ///< one of known_backends(): "osmesa", "null"
  /// m, the deck colour bar spans [-range, +range]; fix it for a whole animation
  /// (e.g. the largest |vertical deck displacement| of the run); 0 = take it from
  /// the first rendered frame and keep it.
  double deck_colour_range_m = 0;
  /// Key frames overriding `camera` when not empty (see CameraKey); `camera` still sets
  /// the member thickness floor.
  std::vector<CameraKey> camera_path;
  /// A picture-in-picture close-up of vehicles[0] in the top-right corner.
  bool inset = false;
  /// The time-history strip under the 3D view (needs FrameState::traces); the colour
  /// bar becomes its vertical axis.
  bool strip = false;
  /// "vertical" (right edge), "horizontal" (bottom right) or "none"; with the strip on,
  /// the bar is drawn as the strip's axis whatever this says (unless "none").
  std::string colour_bar = "vertical";
  /// px, height of the strip; 0 = automatic (a fifth of the frame, at least four lines).
  int strip_height_px = 0;
  /// false: only the title, the peak and the note (a side-by-side panel whose partner
  /// prints the time, speed and factors).
  bool details = true;
  /// Lines the title may wrap onto before it is cut with an ellipsis, 1..3.
  int title_lines = 2;
};

/// Camera preset names: "elevation", "three-quarter" (the wide shot), "follow" (a chase
/// camera behind vehicles[0]), "tracking" (beside vehicles[0], moving with it),
/// "deck-close-up", "truck-close-up" (the picture-in-picture view).
const std::vector<std::string>& known_cameras();

/// Checks ranges and names; throws vbi::InputError naming the field ("render.msaa").
void validate(const RenderSettings& settings);

}  // namespace vbi::render
