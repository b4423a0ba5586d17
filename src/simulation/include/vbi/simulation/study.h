#pragma once
// Running a scene or study and writing the results contract's number files:
// summary.json, histories/CASE.csv, road/CASE.csv, road/CASE-psd.csv. Frames and the
// report are later stages of the command (vbi::media, vbi::report).
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vbi/simulation/case_spec.h"
#include "vbi/simulation/run_case.h"

namespace vbi::simulation {

struct StudyOptions {
  bool render = true;             ///< record the primary realisation's frames (drawn by vbi::media)
  int realisations_override = 0;  ///< > 0 replaces every case's Monte Carlo count
  std::string representation_override;  ///< "modal" / "full" / "" (as in the scene)
  std::string scene_display;            ///< how the scene path is written into summary.json
  std::filesystem::path mode_cache;     ///< mode cache folder (vbi/fem/mode_cache.h); empty: none
  int jobs = 0;  ///< worker threads for cases and realisations; 0 = every core (results do not
                 ///< depend on it)
};

struct CaseOutcome {
  std::shared_ptr<const CaseSpec> spec;  ///< owned here: PreparedCase refers to it
  std::unique_ptr<PreparedCase> prepared;
  std::vector<RealisationResult> realisations;  ///< [0] is the primary (histories, frames)
};

struct StudyResult {
  std::vector<CaseOutcome> outcomes;  ///< in the study's case order
  nlohmann::json summary;             ///< as written to DIR/summary.json
};

/// Solves every case and writes DIR. Returns the outcomes for callers that render or test.
StudyResult run_study(const StudySpec& study, const std::filesystem::path& out_dir,
                      const StudyOptions& options);

/// Modal analysis of every case: prints the table, writes DIR/modes.json and VTK mode shapes.
/// `mode_cache`: as StudyOptions::mode_cache.
void run_modal(const StudySpec& study, const std::filesystem::path& out_dir, int vtk_modes = 10,
               const std::filesystem::path& mode_cache = {});

}  // namespace vbi::simulation
