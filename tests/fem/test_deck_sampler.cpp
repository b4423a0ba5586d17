// DeckSampler (each deck beam's interpolation made once, for influence lines) gives the
// weights of deck_point_weights bit for bit, on a two-line deck with end releases and
// shear deformation, between, on and beyond the lines and at beam ends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fem_test_models.h"
#include "vbi/fem/deck.h"

namespace vbi::fem {
namespace {

/// Deck lines at `ys`, 6 beams of 2 m each along +X (rising slightly), one with a hinge,
/// Timoshenko beams.
void three_line_deck(Model& m, Deck& deck, std::vector<double> ys = {-1.5, 2.0, 5.0}) {
  Section s = testing::test_section();
  s.GAy = s.GAz = 0.3 * s.EA;  // finite shear stiffness: Timoshenko beams
  m.sections.push_back(s);
  deck.x_start = 0.0;
  deck.x_end = 12.0;
  for (double y : ys) {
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
}

TEST(DeckSampler, GivesTheWeightsOfDeckPointWeightsBitForBit) {
  Model m;
  Deck deck;
  three_line_deck(m, deck);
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

TEST(DeckDofs, HoldEveryDofThePointsAtTheirPositionsWeigh) {
  // The rows a run keeps (deck_dofs of its lateral positions) cover every weight
  // deck_point_weights gives at those positions, and leave out the lines it never uses.
  Model m;
  Deck deck;
  three_line_deck(m, deck);
  EXPECT_EQ(deck_lines_at(deck, -3.0), (std::vector<std::size_t>{0}));
  EXPECT_EQ(deck_lines_at(deck, -1.5), (std::vector<std::size_t>{0}));
  EXPECT_EQ(deck_lines_at(deck, 0.0), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(deck_lines_at(deck, 3.0), (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(deck_lines_at(deck, 9.0), (std::vector<std::size_t>{2}));
  for (const std::vector<double>& ys :
       {std::vector<double>{0.3, -0.7}, std::vector<double>{-2.0}, std::vector<double>{4.0, 8.0}}) {
    const std::vector<int> dofs = deck_dofs(m, deck, ys);
    EXPECT_TRUE(std::is_sorted(dofs.begin(), dofs.end()));
    EXPECT_EQ(dofs.size(), 7u * 6u * (ys[0] > 2.0 ? 2u : (ys[0] < -1.5 ? 1u : 2u)));
    auto kept = [&](int dof) { return std::binary_search(dofs.begin(), dofs.end(), dof); };
    for (double y : ys)
      for (double x = 0.0; x <= 12.0; x += 0.25) {
        const DeckPointWeights w = deck_point_weights(m, deck, x, y);
        for (const auto& [dof, v] : w.vertical)
          EXPECT_TRUE(kept(dof)) << x << " " << y << " " << dof;
        for (const auto& [dof, v] : w.lateral)
          EXPECT_TRUE(kept(dof)) << x << " " << y << " " << dof;
      }
  }
  // Lines 0 and 1 only: no DOF of line 2's nodes (14..20).
  for (int dof : deck_dofs(m, deck, {0.5})) EXPECT_LT(dof, 6 * 14);
}

}  // namespace
}  // namespace vbi::fem
