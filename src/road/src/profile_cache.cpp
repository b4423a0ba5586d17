#include "vbi/road/profile_cache.h"

#include <algorithm>
#include <bit>

namespace vbi::road {

namespace {
std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }
}  // namespace

FftProfileCache::Key FftProfileCache::key_of(const RoughnessSpec& spec, double x0,
                                             double max_spacing) {
  // Every input of the samples, by its bits: equal keys mean the same computation.
  return Key{bits(spec.gd_n0),
             bits(spec.waviness),
             bits(spec.n1),
             bits(spec.n2),
             static_cast<std::uint64_t>(static_cast<std::int64_t>(spec.harmonics)),
             spec.seed,
             static_cast<std::uint64_t>(spec.convention),
             bits(spec.track_coherence),
             bits(x0),
             bits(max_spacing)};
}

std::shared_ptr<FftProfileCache::Entry> FftProfileCache::entry_for(const RoughnessSpec& spec,
                                                                   double x0, double x1,
                                                                   double max_spacing) {
  auto& slot = entries_[key_of(spec, x0, max_spacing)];
  if (!slot) {
    slot = std::make_shared<Entry>();
    slot->x1 = x1;
  }
  return slot;
}

void FftProfileCache::reserve(const RoughnessSpec& spec, double x0, double x1, double max_spacing) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Entry& e = *entry_for(spec, x0, x1, max_spacing);
  // Once a get() has fixed the end, the table is (being) made to it: a longer reservation
  // then gets a table of its own from get(), never this one too short.
  if (!e.fixed) e.x1 = std::max(e.x1, x1);
}

std::shared_ptr<const SampledProfile> FftProfileCache::get(const RoughnessSpec& spec, double x0,
                                                           double x1, double max_spacing) {
  std::shared_ptr<Entry> entry;
  double end = x1;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    entry = entry_for(spec, x0, x1, max_spacing);
    // The first get() fixes the end (the largest reserved, or this x1 if larger); a longer
    // one asked for after that is made apart.
    if (!entry->fixed) entry->x1 = std::max(entry->x1, x1);
    entry->fixed = true;
    end = entry->x1;
  }
  if (x1 > end)
    return tabulate_by_fft(std::make_shared<HarmonicProfile>(spec), x0, x1, max_spacing);
  // Made outside the lock, so tables of other seeds are made at the same time; a second
  // caller of this key waits for the first. An exception leaves the flag unset (retried).
  std::call_once(entry->made, [&] {
    entry->table = tabulate_by_fft(std::make_shared<HarmonicProfile>(spec), x0, end, max_spacing);
  });
  return entry->table;
}

std::size_t FftProfileCache::size() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = 0;
  for (const auto& [key, entry] : entries_)
    if (entry->fixed) ++n;
  return n;
}

}  // namespace vbi::road
