#include "vbi/render/layout.h"

#include <algorithm>
#include <cmath>

namespace vbi::render {

std::pair<RenderSettings, RenderSettings> stacked_panel_settings(const RenderSettings& base) {
  // A fifth of the frame for the strip (even, at least 48 px), the rest split evenly so
  // both bridges are drawn at the same size.
  const int strip = std::max(48, static_cast<int>(std::lround(0.22 * base.height / 2)) * 2);
  const int top_h = std::max(16, (base.height - strip) / 4 * 2);
  RenderSettings top = base;
  top.height = top_h;
  top.strip = false;
  top.inset = false;
  top.colour_bar = "none";
  top.details = false;
  top.title_lines = 1;
  RenderSettings bottom = top;
  bottom.height = base.height - top_h;
  bottom.strip = true;
  bottom.strip_height_px = strip;
  bottom.colour_bar = "vertical";
  bottom.details = true;
  return {top, bottom};
}

Image stack_vertically(const Image& top, const Image& bottom) {
  Image out(std::max(top.width, bottom.width), top.height + bottom.height, 8, 10, 14);
  for (int y = 0; y < top.height; ++y)
    std::copy_n(top.pixel(0, y), 4 * static_cast<std::size_t>(top.width), out.pixel(0, y));
  for (int y = 2; y < bottom.height; ++y)
    std::copy_n(bottom.pixel(0, y), 4 * static_cast<std::size_t>(bottom.width),
                out.pixel(0, top.height + y));
  return out;
}

}  // namespace vbi::render
