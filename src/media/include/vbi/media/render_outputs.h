#pragma once
// Frames, stills and animations of a finished study (after simulation::run_study).
#include <filesystem>
#include <vector>

#include "vbi/simulation/study.h"

namespace vbi::media {

/// Renders frames, stills and animations of the primary realisation of every case with
/// rendering on, adds their paths to DIR/summary.json (written by run_study) and rewrites
/// it atomically.
void render_outputs(const std::filesystem::path& out, const simulation::StudySpec& study,
                    const std::vector<simulation::CaseOutcome>& outcomes);

}  // namespace vbi::media
