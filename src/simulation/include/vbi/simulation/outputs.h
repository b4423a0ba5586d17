#pragma once
// The stages after the numbers: console table and report (frames: vbi::media).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "vbi/simulation/study.h"

namespace vbi::simulation {

/// Prints the per-case maxima (and reductions for studies) to stdout.
void print_summary_table(const nlohmann::json& summary);

/// Writes DIR/report.html from the files in DIR.
void build_report(const std::filesystem::path& out);

}  // namespace vbi::simulation
