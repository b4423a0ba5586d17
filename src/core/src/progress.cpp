#include "vbi/core/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "vbi/core/log.h"

namespace vbi {

Progress::Progress(std::string label, double total)
    : label_(std::move(label)),
      total_(total > 0 ? total : 1.0),
      enabled_(log::level() != log::Level::kQuiet && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_ - std::chrono::seconds(1)) {}

Progress::~Progress() { finish(); }

void Progress::update(double done) {
  if (!enabled_) return;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || finished_) return;
  auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  // Totals from different workers can arrive slightly out of order: never step back.
  shown_ = std::max(shown_, done);
  double frac = std::clamp(shown_ / total_, 0.0, 1.0);
  double elapsed = std::chrono::duration<double>(now - start_).count();
  double eta = frac > 1e-6 ? elapsed * (1.0 - frac) / frac : 0.0;
  fmt::print(stderr, "\r\033[K{}: {:5.1f}%  elapsed {:.0f} s  eta {:.0f} s", label_, 100.0 * frac,
             elapsed, eta);
  std::fflush(stderr);
}

void Progress::finish() {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  fmt::print(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace vbi
