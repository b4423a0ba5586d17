#pragma once
// Visual regression of two results folders (vbi compare REF NEW --out DIR): the frames,
// stills and posters of REF paired by relative path with those of NEW and measured.
#include <filesystem>
#include <string>
#include <vector>

namespace vbi::media {

/// Tolerances as in the golden tests (tests/golden/README.md).
struct CompareTolerance {
  int channel = 24;      ///< 0..255: a pixel fails when any channel differs by more
  double share = 0.005;  ///< 0..1: an image fails when more of its pixels fail
};

struct ImageComparison {
  std::string path;  ///< relative to the results folders
  bool same_size = true;
  int largest_channel_difference = 0;  ///< 0..255
  double failing_share = 0;            ///< 0..1
  bool passed = true;
  std::string diff;  ///< relative to DIR, written for failures only
};

struct CompareReport {
  std::vector<ImageComparison> images;  ///< sorted by path
  int failures = 0;
};

/// The PNGs that take part: frames/**, stills/**, animation/*.png, relative, sorted.
std::vector<std::string> comparable_images(const std::filesystem::path& results);

/// Compares every image of `ref` with the same path in `fresh` (in parallel), writes
/// DIR/diff/PATH (diff images of failures), DIR/compare.json and DIR/compare.html (the
/// failures side by side). Throws vbi::InputError when a folder is missing or has no
/// images, or when the two sets of paths differ (naming the first path missing from
/// each side), or a PNG cannot be read.
CompareReport compare_results(const std::filesystem::path& ref, const std::filesystem::path& fresh,
                              const std::filesystem::path& out, const CompareTolerance& tol);

}  // namespace vbi::media
