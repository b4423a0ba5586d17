#pragma once
// Diverging colour map for signed quantities centred on zero: Moreland's
// "cool to warm" map (K. Moreland, "Diverging Color Maps for Scientific
// Visualization", ISVC 2009, section 4), interpolated in his Msh colour space so
// lightness falls symmetrically from the white-ish centre to blue and red ends.
#include <array>

namespace vbi::render {

/// sRGB colour, channels 0..1.
using Rgb = std::array<double, 3>;

/// Colour for t in [0, 1] (0 = cool end, 0.5 = neutral, 1 = warm end); t is clamped.
Rgb cool_warm(double t);
/// Colour for a signed value: -range -> cool end, 0 -> neutral, +range -> warm end.
/// range > 0 (m or any unit); values beyond the range saturate. Tabulated: within 1e-4
/// of cool_warm() per channel.
Rgb diverging_colour(double value, double range);
/// CIE L* (0..100) of an sRGB colour (D65), used to test perceptual ordering.
double lightness(const Rgb& srgb);

}  // namespace vbi::render
