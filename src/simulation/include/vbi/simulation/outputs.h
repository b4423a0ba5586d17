#pragma once
// The console table of a finished run (frames: vbi::media; the report: vbi::report).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "vbi/simulation/study.h"

namespace vbi::simulation {

/// Prints the per-case maxima (and reductions for studies) to stdout.
void print_summary_table(const nlohmann::json& summary);

}  // namespace vbi::simulation
