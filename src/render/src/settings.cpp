#include "vbi/render/settings.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "vbi/core/error.h"
#include "vbi/render/engine.h"

namespace vbi::render {
namespace {
void require(bool ok, const std::string& key, const std::string& message) {
  if (!ok) throw InputError({}, "render." + key, message);
}
std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& n : v) s += (s.empty() ? "" : ", ") + n;
  return s;
}
}  // namespace

void validate(const RenderSettings& s) {
  require(s.width >= 16 && s.width <= 8192, "width",
          fmt::format("expected 16..8192 pixels, found {}", s.width));
  require(s.height >= 16 && s.height <= 8192, "height",
          fmt::format("expected 16..8192 pixels, found {}", s.height));
  require(s.msaa >= 1 && s.msaa <= 64, "msaa",
          fmt::format("expected 1..64 samples, found {}", s.msaa));
  require(std::isfinite(s.fps) && s.fps > 0 && s.fps <= 240, "fps",
          fmt::format("expected 0 < fps <= 240, found {}", s.fps));
  require(std::isfinite(s.amplification) && s.amplification >= 0, "amplification",
          fmt::format("expected >= 0 (0 = automatic), found {}", s.amplification));
  require(std::isfinite(s.vehicle_amplification) && s.vehicle_amplification >= 0,
          "vehicle_amplification",
          fmt::format("expected >= 0 (0 = same as the bridge), found {}", s.vehicle_amplification));
  require(
      std::isfinite(s.deck_colour_range_m) && s.deck_colour_range_m >= 0, "deck_colour_range",
      fmt::format("expected >= 0 m (0 = from the first frame), found {}", s.deck_colour_range_m));
  const auto& cams = known_cameras();
  require(std::find(cams.begin(), cams.end(), s.camera) != cams.end(), "camera",
          fmt::format("unknown camera preset '{}'; known presets: {}", s.camera, joined(cams)));
  for (std::size_t k = 0; k < s.camera_path.size(); ++k) {
    const auto& key = s.camera_path[k];
    const std::string name = fmt::format("camera_path[{}]", k);
    require(std::isfinite(key.time_s), name + ".t_s", "expected a finite time");
    require(k == 0 || key.time_s > s.camera_path[k - 1].time_s, name + ".t_s",
            "key frame times must increase strictly");
    require(key.preset.empty() || std::find(cams.begin(), cams.end(), key.preset) != cams.end(),
            name + ".preset",
            fmt::format("unknown camera preset '{}'; known presets: {}", key.preset, joined(cams)));
    require(!key.preset.empty() || (key.eye && key.target), name,
            "give a preset, or both eye and target");
    require(key.fov_y_deg == 0 || (key.fov_y_deg >= 1 && key.fov_y_deg <= 120), name + ".fov_deg",
            fmt::format("expected 1..120 degrees, found {}", key.fov_y_deg));
  }
  static const std::vector<std::string> bars{"vertical", "horizontal", "none"};
  require(std::find(bars.begin(), bars.end(), s.colour_bar) != bars.end(), "colour_bar",
          fmt::format("unknown colour bar '{}'; known: {}", s.colour_bar, joined(bars)));
  require(s.title_lines >= 1 && s.title_lines <= 3, "title_lines",
          fmt::format("expected 1..3, found {}", s.title_lines));
  const auto& backs = known_backends();
  require(std::find(backs.begin(), backs.end(), s.backend) != backs.end(), "backend",
          fmt::format("unknown render backend '{}'; known backends: {}", s.backend, joined(backs)));
}

}  // namespace vbi::render
