#pragma once
// A single self-overwriting progress line on stderr, shown only when stderr is a
// terminal and the verbosity is not quiet. Updates are rate-limited, and may come
// from several worker threads at once: a caller that finds the line busy skips its
// update instead of waiting.
#include <chrono>
#include <mutex>
#include <string>

namespace vbi {

class Progress {
 public:
  /// `total` is in the caller's units (steps, frames); must be > 0.
  Progress(std::string label, double total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Thread-safe; `done` is the caller's running total (not an increment).
  void update(double done);
  /// Clears the line; further updates are ignored. Call after the workers have joined.
  void finish();
  bool enabled() const { return enabled_; }

 private:
  std::string label_;
  double total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  double shown_ = 0;  ///< largest `done` shown so far
  std::mutex mutex_;  ///< guards last_, shown_, finished_ and the terminal line
};

}  // namespace vbi
