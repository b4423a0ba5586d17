#pragma once
// Frame layouts built from several renders: the side-by-side comparison as two
// full-width panels stacked, the lower one carrying the shared colour bar and strip.
#include <utility>

#include "vbi/render/image.h"
#include "vbi/render/settings.h"

namespace vbi::render {

/// Settings of the two panels of a stacked comparison of total size base.width x
/// base.height: equal 3D views; the top panel prints the title and peak only and has
/// no colour bar; the bottom one prints the details and holds the strip (with both
/// histories) whose axis is the one colour bar. base.height >= 64.
std::pair<RenderSettings, RenderSettings> stacked_panel_settings(const RenderSettings& base);

/// `top` above `bottom` (the wider sets the width; the narrower is padded dark), a
/// two-pixel dark rule at the top of `bottom` marking the seam.
Image stack_vertically(const Image& top, const Image& bottom);

}  // namespace vbi::render
