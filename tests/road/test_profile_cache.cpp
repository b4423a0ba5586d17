#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "vbi/road/profile_cache.h"

namespace vbi::road {
namespace {

// Heights and slopes at stations all over [x0, x1] (at every fraction of the 2 cm grid), by
// their bits. (mean_height is the harmonic source's in both.)
void expect_same_bits_over(const SampledProfile& shared, const SampledProfile& own, double x0,
                           double x1) {
  int compared = 0;
  for (double x = x0; x <= x1; x += 0.0731) {
    for (int track = 0; track < 2; ++track) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(shared.height(x, track)),
                std::bit_cast<std::uint64_t>(own.height(x, track)))
          << "height at " << x << " m, track " << track;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(shared.slope(x, track)),
                std::bit_cast<std::uint64_t>(own.slope(x, track)))
          << "slope at " << x << " m, track " << track;
    }
    ++compared;
  }
  EXPECT_GT(compared, 1000);
}

TEST(FftProfileCache, OneSharedTableEqualsEachStretchsOwnTableBitForBit) {
  RoughnessSpec spec;
  spec.track_coherence = 0.5;
  spec.seed = 11;
  const double x0 = -37.25;
  // Ends as a study's cases give them (time steps a little apart), and one two FFT blocks
  // (1 / dn = 355 m) further: the longest is the shared table.
  const std::vector<double> ends{512.031, 512.4, 511.97, 880.5};
  FftProfileCache cache;
  for (double x1 : ends) cache.reserve(spec, x0, x1, 0.02);
  std::vector<std::shared_ptr<const SampledProfile>> shared;
  for (double x1 : ends) shared.push_back(cache.get(spec, x0, x1, 0.02));
  EXPECT_EQ(cache.size(), 1u);
  for (std::size_t k = 0; k < ends.size(); ++k) {
    EXPECT_EQ(shared[k], shared.front()) << "one table for every stretch";
    const auto own = tabulate_by_fft(std::make_shared<HarmonicProfile>(spec), x0, ends[k], 0.02);
    EXPECT_LE(own->samples(), shared[k]->samples());
    expect_same_bits_over(*shared[k], *own, x0, ends[k]);
  }
}

TEST(FftProfileCache, OtherSeedsStartsAndLateLongerStretchesGetTheirOwn) {
  RoughnessSpec a;
  a.seed = 3;
  RoughnessSpec b = a;
  b.seed = 4;
  FftProfileCache cache;
  const auto ta = cache.get(a, 0.0, 300.0, 0.02);
  const auto tb = cache.get(b, 0.0, 300.0, 0.02);
  const auto tc = cache.get(a, 0.5, 300.0, 0.02);
  EXPECT_NE(ta, tb);
  EXPECT_NE(ta, tc);
  EXPECT_EQ(cache.size(), 3u);
  EXPECT_NE(ta->height(100.0, 0), tb->height(100.0, 0));
  // Asked for after the shared one was made: a longer stretch is a table of its own, still
  // the fresh table's numbers.
  const auto longer = cache.get(a, 0.0, 420.0, 0.02);
  EXPECT_NE(longer, ta);
  const auto own = tabulate_by_fft(std::make_shared<HarmonicProfile>(a), 0.0, 420.0, 0.02);
  expect_same_bits_over(*longer, *own, 0.0, 420.0);
  // A shorter one is answered by the shared table.
  EXPECT_EQ(cache.get(a, 0.0, 200.0, 0.02), ta);
}

// A study whose cases are prepared while others already run (vbi run's pipelined schedule)
// may reserve a longer stretch after the shared table was made: that reservation must not
// make get() hand out the shorter shared table for the longer stretch.
TEST(FftProfileCache, AReservationAfterTheFirstGetLeavesTheSharedTablesEnd) {
  RoughnessSpec spec;
  spec.seed = 9;
  FftProfileCache cache;
  cache.reserve(spec, 0.0, 300.0, 0.02);
  const auto shared = cache.get(spec, 0.0, 300.0, 0.02);
  cache.reserve(spec, 0.0, 450.0, 0.02);
  const auto longer = cache.get(spec, 0.0, 450.0, 0.02);
  EXPECT_NE(longer, shared);
  EXPECT_GE(longer->samples(), shared->samples());
  const auto own = tabulate_by_fft(std::make_shared<HarmonicProfile>(spec), 0.0, 450.0, 0.02);
  expect_same_bits_over(*longer, *own, 0.0, 450.0);
  EXPECT_EQ(cache.get(spec, 0.0, 250.0, 0.02), shared);
}

TEST(FftProfileCache, ThreadsAskingForOneSeedAtOnceShareOneTable) {
  RoughnessSpec spec;
  spec.seed = 5;
  FftProfileCache cache;
  cache.reserve(spec, -5.0, 400.0, 0.02);
  std::vector<std::shared_ptr<const SampledProfile>> got(4);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < got.size(); ++k)
    threads.emplace_back([&, k] { got[k] = cache.get(spec, -5.0, 390.0 + k, 0.02); });
  for (auto& t : threads) t.join();
  for (const auto& g : got) EXPECT_EQ(g, got.front());
  EXPECT_EQ(cache.size(), 1u);
}

TEST(FftProfileCache, AnInvalidSpecThrowsOnEveryCall) {
  RoughnessSpec spec;
  spec.n2 = spec.n1;  // empty band
  FftProfileCache cache;
  EXPECT_THROW(cache.get(spec, 0.0, 10.0, 0.02), std::exception);
  EXPECT_THROW(cache.get(spec, 0.0, 10.0, 0.02), std::exception);
}

}  // namespace
}  // namespace vbi::road
