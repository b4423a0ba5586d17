// DeckSampler (each deck beam's interpolation made once, for influence lines) gives the
// weights of deck_point_weights bit for bit, on a two-line deck with end releases and
// shear deformation, between, on and beyond the lines and at beam ends.
#include <gtest/gtest.h>

#include <cmath>

#include "fem_test_models.h"
#include "vbi/fem/deck.h"

namespace vbi::fem {
namespace {

TEST(DeckSampler, GivesTheWeightsOfDeckPointWeightsBitForBit) {
  Section s = testing::test_section();
  s.GAy = s.GAz = 0.3 * s.EA;  // finite shear stiffness: Timoshenko beams
  Model m;
  m.sections.push_back(s);
  Deck deck;
  deck.x_start = 0.0;
  deck.x_end = 12.0;
  for (double y : {-1.5, 2.0}) {
    DeckLine line;
    line.y = y;
    const int first = static_cast<int>(m.nodes.size());
    for (int i = 0; i <= 6; ++i) m.nodes.push_back({Eigen::Vector3d(2.0 * i, y, 0.1 * i)});
    for (int i = 0; i < 6; ++i) {
      Beam b;
      b.node_i = first + i;
      b.node_j = first + i + 1;
      b.section = 0;
      b.shear_deformation = true;
      if (i == 2) b.release_j = (1u << kRy) | (1u << kRz);  // a hinge
      line.beams.push_back(static_cast<int>(m.beams.size()));
      m.beams.push_back(b);
    }
    deck.lines.push_back(line);
  }
  const DeckSampler sampler(m, deck);
  int compared = 0;
  for (double y : {-3.0, -1.5, 0.0, 0.7, 2.0, 4.0})
    for (double x = -0.5; x <= 12.5; x += 0.37) {
      for (double xx : {x, std::round(x / 2.0) * 2.0}) {  // also exactly at nodes
        const DeckPointWeights a = deck_point_weights(m, deck, xx, y);
        const DeckPointWeights b = sampler.weights(xx, y);
        EXPECT_EQ(a.on_deck, b.on_deck);
        EXPECT_EQ(a.vertical, b.vertical) << xx << " " << y;
        EXPECT_EQ(a.lateral, b.lateral) << xx << " " << y;
        compared += a.on_deck ? 1 : 0;
      }
    }
  EXPECT_GT(compared, 300);
}

}  // namespace
}  // namespace vbi::fem
