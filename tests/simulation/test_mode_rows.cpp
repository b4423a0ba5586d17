// A modal bridge that keeps only the deck's mode-shape rows (numbers-only runs, issue 11)
// gives bit for bit the runs of one that keeps every row, with or without the mode cache,
// and refuses what it cannot give (full displacements, rows it does not hold).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "case_text.h"
#include "paper_beam.h"
#include "temp_dir.h"
#include "vbi/core/error.h"
#include "vbi/simulation/run_case.h"

namespace vbi::simulation {
namespace {

namespace fs = std::filesystem;

const std::string kScene = test::paper_beam_bridge(20) + R"([analysis]
modes = 14
damping_ratio = 0.02
steps_per_period = 20.0
[[vehicles]]
preset = "sprung-mass"
speed_m_s = 20.0
start_m = -5.0
[road.roughness]
class = "B"
seed = 7
)";

/// The beam with a pier under midspan: two vertical members to a fixed foot, whose free
/// middle node is not on the deck, so the deck's rows are a strict subset of the model's.
CaseSpec with_pier() {
  CaseSpec c = test::parse_case(kScene);
  auto b = std::make_shared<bridges::GeneratedBridge>(*c.bridge);
  fem::Model& m = b->model;
  int mid = 0;
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    if (std::abs(m.nodes[i].position.x() - 15.0) < std::abs(m.nodes[mid].position.x() - 15.0))
      mid = static_cast<int>(i);
  const Eigen::Vector3d top = m.nodes[static_cast<std::size_t>(mid)].position;
  m.nodes.push_back({top - Eigen::Vector3d(0, 0, 6.0)});
  m.nodes.push_back({top - Eigen::Vector3d(0, 0, 3.0)});
  const int foot = static_cast<int>(m.nodes.size()) - 2, middle = foot + 1;
  for (auto [i, j] : {std::pair{foot, middle}, std::pair{middle, mid}}) {
    fem::Beam pier;
    pier.node_i = i;
    pier.node_j = j;
    pier.section = 0;
    pier.orientation = Eigen::Vector3d::UnitX();
    m.beams.push_back(pier);
  }
  m.supports.push_back({foot, fem::kAllDofs});
  c.bridge = b;
  return c;
}

using vbi::test::TempDir;

RealisationResult run(const PreparedCase& p) {
  return run_realisation(p, p.base_seed(), RunOptions{});
}

void expect_same_run(const RealisationResult& a, const RealisationResult& b) {
  ASSERT_EQ(a.history.rows.size(), b.history.rows.size());
  for (std::size_t i = 0; i < a.history.rows.size(); ++i)
    ASSERT_EQ(a.history.rows[i], b.history.rows[i]) << "history row " << i;
  for (const auto& [name, p] : a.probes) {
    const auto& q = b.probes.at(name);
    EXPECT_EQ(p.deflection_min_m, q.deflection_min_m);
    EXPECT_EQ(p.velocity_absmax_m_s, q.velocity_absmax_m_s);
    EXPECT_EQ(p.acceleration_absmax_m_s2, q.acceleration_absmax_m_s2);
  }
  EXPECT_EQ(a.envelope.w_min_m, b.envelope.w_min_m);
  EXPECT_EQ(a.envelope.a_absmax_m_s2, b.envelope.a_absmax_m_s2);
  ASSERT_EQ(a.vehicles.size(), b.vehicles.size());
  for (std::size_t k = 0; k < a.vehicles.size(); ++k)
    EXPECT_EQ(a.vehicles[k].body_vertical_acceleration_absmax_m_s2,
              b.vehicles[k].body_vertical_acceleration_absmax_m_s2);
}

TEST(ModeRows, DeckRowsGiveTheRunOfEveryRowBitForBit) {
  const CaseSpec spec = with_pier();
  const PreparedCase every(spec, {}, ShapeScope{});
  const PreparedCase deck(spec, {}, ShapeScope::deck());
  const auto dofs = fem::deck_dofs(spec.bridge->model, spec.bridge->deck, deck_positions(spec));
  ASSERT_LT(static_cast<int>(dofs.size()), every.system().full_size());  // the pier is left out
  const std::vector<int>& column = deck.modes().rows.column;
  EXPECT_EQ(std::count_if(column.begin(), column.end(), [](int c) { return c >= 0; }),
            static_cast<long>(dofs.size()));
  EXPECT_EQ(deck.modes().rows.modes(), kDeckModes);
  EXPECT_EQ(deck.modes().shapes_full.size(), 0);
  EXPECT_EQ(deck.modes().shapes.size(), 0);
  EXPECT_EQ(deck.modes_used(), every.modes_used());
  expect_same_run(run(every), run(deck));

  // Frames need every row: the deck-only bridge says so instead of drawing a wrong shape.
  const Eigen::VectorXd q = Eigen::VectorXd::Ones(deck.bridge().size());
  EXPECT_EQ(every.bridge().full_displacement(q).size(), every.system().full_size());
  EXPECT_THROW(deck.bridge().full_displacement(q), Error);
  const int pier_uz = 6 * (static_cast<int>(spec.bridge->model.nodes.size()) - 1) + 2;
  EXPECT_THROW(deck.bridge().project({{pier_uz, 1.0}}), Error);
  EXPECT_NO_THROW(every.bridge().project({{pier_uz, 1.0}}));
  // The translation bounds cover the whole structure, the pier included.
  const Eigen::VectorXd a = every.bridge().coordinate_limits(1.0);
  const Eigen::VectorXd b = deck.bridge().coordinate_limits(1.0);
  EXPECT_TRUE(a == b);
}

TEST(ModeRows, CachedDeckRowsGiveTheUncachedRun) {
  TempDir tmp;
  const CaseSpec spec = with_pier();
  const RealisationResult fresh = run(PreparedCase(spec, {}, ShapeScope{}));
  const PreparedCase stored(spec, tmp.path(), ShapeScope::deck());  // miss: solved, stored
  const PreparedCase read(spec, tmp.path(), ShapeScope::deck());    // hit: rows read
  const PreparedCase read_all(spec, tmp.path(), ShapeScope{});
  expect_same_run(fresh, run(stored));
  expect_same_run(fresh, run(read));
  expect_same_run(fresh, run(read_all));
}

}  // namespace
}  // namespace vbi::simulation
