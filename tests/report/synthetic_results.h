#pragma once
// A small synthetic results folder (what `vbi run` writes) for the report tests:
// a study of a baseline and two schemes of two cases each, or a single case.
#include <filesystem>

namespace vbi::report::testing {

struct SyntheticOptions {
  bool study = true;          ///< baseline + 2 schemes x 2 cases; false: one case, no baseline
  int history_rows = 3000;    ///< rows per histories/CASE.csv
  bool hostile_label = true;  ///< one case label carries "<script>" to test escaping
  int still_width = 320;      ///< px; 1280 for the renderer's real size (size tests)
};

/// Writes summary.json, histories/, road/, stills/ under `dir` (created, emptied first).
void write_synthetic_results(const std::filesystem::path& dir,
                             const SyntheticOptions& options = {});

/// A fresh folder for one test under the build tree.
std::filesystem::path fixture_dir(const std::string& name);

/// Writes an RGB PNG of the given size with a colour gradient (libpng).
void write_test_png(const std::filesystem::path& path, int width, int height);

}  // namespace vbi::report::testing
