#include <gtest/gtest.h>

#include <cmath>

#include "vbi/render/colour_map.h"

namespace vbi::render {
namespace {

TEST(ColourMap, EndpointsAreMorelandsCoolAndWarm) {
  // Moreland (2009) table 1: cool (59, 76, 192), warm (180, 4, 38); within half a level.
  const Rgb cool = cool_warm(0), warm = cool_warm(1);
  EXPECT_NEAR(cool[0] * 255, 59, 0.6);
  EXPECT_NEAR(cool[1] * 255, 76, 0.6);
  EXPECT_NEAR(cool[2] * 255, 192, 0.6);
  EXPECT_NEAR(warm[0] * 255, 180, 0.6);
  EXPECT_NEAR(warm[1] * 255, 4, 0.6);
  EXPECT_NEAR(warm[2] * 255, 38, 0.6);
}

TEST(ColourMap, CentreIsALightNeutral) {
  // The midpoint is the unsaturated Msh colour of magnitude 88, i.e. L* = 88 grey
  // (Moreland 2009, section 4: M_mid = max(M1, M2, 88) with s = 0).
  const Rgb mid = cool_warm(0.5);
  EXPECT_NEAR(lightness(mid), 88.0, 0.5);
  EXPECT_NEAR(mid[0], mid[1], 0.01);
  EXPECT_NEAR(mid[1], mid[2], 0.01);
}

TEST(ColourMap, LightnessFallsMonotonicallyFromTheCentre) {
  double previous_cool = lightness(cool_warm(0.5)), previous_warm = previous_cool;
  for (int k = 1; k <= 50; ++k) {
    const double d = 0.5 * k / 50.0;
    const double lc = lightness(cool_warm(0.5 - d)), lw = lightness(cool_warm(0.5 + d));
    EXPECT_LT(lc, previous_cool + 1e-9) << "t = " << 0.5 - d;
    EXPECT_LT(lw, previous_warm + 1e-9) << "t = " << 0.5 + d;
    previous_cool = lc;
    previous_warm = lw;
  }
}

TEST(ColourMap, DivergingColourIsCentredOnZeroAndSaturates) {
  const Rgb zero = diverging_colour(0.0, 0.02), mid = cool_warm(0.5);
  for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(zero[c], mid[c]);
  const Rgb beyond = diverging_colour(-5.0, 0.02), end = cool_warm(0);
  for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(beyond[c], end[c]);
  const Rgb up = diverging_colour(0.01, 0.02), quarter = cool_warm(0.75);
  for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(up[c], quarter[c]);
  const Rgb nan = cool_warm(std::nan(""));
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isfinite(nan[c]));
}

// The tabulated map behind diverging_colour() against the exact Msh interpolation, between
// and at the table's knots: a deck coloured from the table is the same to far below one
// 8-bit step (1/255 = 4e-3).
TEST(ColourMap, TabulatedDivergingColourFollowsTheExactMap) {
  double worst = 0;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k / 20000.0;
    const Rgb a = diverging_colour(2 * t - 1, 1.0), b = cool_warm(t);
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(a[c] - b[c]));
  }
  EXPECT_LT(worst, 1e-4);  // measured 6.8e-5
  const Rgb below = diverging_colour(-7, 1.0), above = diverging_colour(7, 1.0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_DOUBLE_EQ(below[c], cool_warm(0)[c]);
    EXPECT_DOUBLE_EQ(above[c], cool_warm(1)[c]);
  }
}

}  // namespace
}  // namespace vbi::render
