#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "vbi/simulation/study.h"

namespace vbi::simulation {
namespace {

TEST(GroupOrder, LongestFirstTiesInListOrder) {
  const std::vector<double> work{3.0, 9.0, 3.0, 1.0, 9.0, 5.0};
  const std::vector<std::size_t> order = longest_first(work);
  EXPECT_EQ(order, (std::vector<std::size_t>{1, 4, 5, 0, 2, 3}));
  EXPECT_TRUE(longest_first({}).empty());
}

// The greedy schedule of longest-first groups on two workers against list order: with the
// built-in study's groups (two per case, retained modes 641 .. 1387, first groups half a
// member heavier) longest first finishes within a tenth of the smallest group of the even
// split (160 work units over it, of 3205 for the smallest; shortest first would be 990 over).
TEST(GroupOrder, LongestFirstBalancesTheBuiltInStudysGroupsOnTwoWorkers) {
  const std::vector<double> modes{1387, 641, 959, 1312, 1143, 1376, 1359};
  std::vector<double> work;
  for (double m : modes) work.push_back(m * 5.5);  // the primaries' groups
  for (double m : modes) work.push_back(m * 5.0);
  auto makespan = [&](const std::vector<std::size_t>& order) {
    double busy[2] = {0, 0};
    for (std::size_t g : order) *std::min_element(busy, busy + 2) += work[g];
    return std::max(busy[0], busy[1]);
  };
  double total = 0;
  for (double w : work) total += w;
  const double smallest = *std::min_element(work.begin(), work.end());
  EXPECT_LE(makespan(longest_first(work)), total / 2 + 0.1 * smallest);
}

}  // namespace
}  // namespace vbi::simulation
