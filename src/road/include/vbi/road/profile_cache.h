#pragma once
// Road tables shared between the cases of a study. A study repeats every case with the same
// road seeds (the built-in one: 7 cases x the same 10 seeds), and a table's samples depend
// only on the roughness spec, the seed, its start x0 and the spacing: sample j is computed at
// x0 + j dx in blocks that start at x0 (tabulate_by_fft), whatever the end x1, which only sets
// how many there are. So the cases' tables of one seed differ only in length (their end is the
// last tyre's position at the case's end time, and the time steps differ a little), and one
// table as long as the longest answers every station inside each case's own stretch with the
// same bits as the case's own table: the same samples, the same index and fraction. Only a
// read beyond a case's own end could differ (the case's own table asks the harmonic source
// there); callers read inside their stretch (run_case.cpp tabulates 5 m beyond the tyres).
// Thread-safe; the tables are immutable once made.
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>

#include "vbi/road/profile.h"
#include "vbi/road/sampled.h"

namespace vbi::road {

class FftProfileCache {
 public:
  /// Announces that get() will be asked for this table: the shared table of (spec, x0,
  /// max_spacing) is made to reach the largest x1 announced before its first get(). One
  /// announced later changes nothing (a get() beyond the shared table's end makes its own);
  /// thread-safe, like get().
  void reserve(const RoughnessSpec& spec, double x0, double x1, double max_spacing);
  /// A table equal, bit for bit at every station in its own range [x0, x1], to
  /// tabulate_by_fft(HarmonicProfile(spec), x0, x1, max_spacing): the shared one for these
  /// exact inputs (x1 aside), made on the first call to reach the largest reserved x1 (or this
  /// x1 if larger), or a table of its own if a longer x1 is asked for after that. A failing
  /// spec throws as the HarmonicProfile constructor does, on every call.
  std::shared_ptr<const SampledProfile> get(const RoughnessSpec& spec, double x0, double x1,
                                            double max_spacing);
  /// How many distinct shared tables have been asked for by get().
  std::size_t size() const;

 private:
  using Key = std::array<std::uint64_t, 10>;
  static Key key_of(const RoughnessSpec& spec, double x0, double max_spacing);
  struct Entry {
    double x1 = 0;       ///< m, the end the table is (to be) made to
    bool fixed = false;  ///< x1 fixed by a get() (under the mutex)
    std::once_flag made;
    std::shared_ptr<const SampledProfile> table;
  };
  /// The entry of these inputs, made (to end at x1) if new; under mutex_.
  std::shared_ptr<Entry> entry_for(const RoughnessSpec& spec, double x0, double x1,
                                   double max_spacing);
  mutable std::mutex mutex_;
  std::map<Key, std::shared_ptr<Entry>> entries_;
};

}  // namespace vbi::road
