#pragma once
// Running a scene or study and writing the results contract's number files:
// summary.json, histories/CASE.csv, road/CASE.csv, road/CASE-psd.csv. Frames and the
// report are later stages of the command (vbi::media, vbi::report).
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vbi/simulation/case_spec.h"
#include "vbi/simulation/run_case.h"

namespace vbi::simulation {

/// One integration task: realisation `realisation` (0 = the primary) of case `case_index`.
struct StudyTask {
  std::size_t case_index = 0;
  int realisation = 0;
};

/// Runs task t (an index into the task list) in this process and returns its result.
using RunTaskFn = std::function<RealisationResult(std::size_t t)>;
/// Replaces run_study's local loop over the tasks (MPI ranks, merging shards): fills
/// results[t] for every task, or throws. `run_task` solves one task here.
using TaskExecutor =
    std::function<void(const std::vector<StudyTask>& tasks, const RunTaskFn& run_task,
                       std::vector<RealisationResult>& results)>;

struct StudyOptions {
  bool render = true;             ///< record the primary realisation's frames (drawn by vbi::media)
  int realisations_override = 0;  ///< > 0 replaces every case's Monte Carlo count
  std::string representation_override;  ///< "modal" / "full" / "" (as in the scene)
  std::string scene_display;            ///< how the scene path is written into summary.json
  std::filesystem::path mode_cache;     ///< mode cache folder (vbi/fem/mode_cache.h); empty: none
  int jobs = 0;  ///< worker threads for cases and realisations; 0 = every core (results do not
                 ///< depend on it)
  /// Shard K of N (--shard K/N, K in [1, N]): solve tasks t with t % N == K - 1 and write
  /// them as a shard folder (vbi/simulation/task_io.h) instead of the results. 0: no shard.
  int shard_index = 0, shard_count = 0;
  TaskExecutor executor;  ///< empty: every task here, on `jobs` threads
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

/// The case as run_study runs it: the options' realisation and representation overrides applied.
CaseSpec effective_case(const CaseSpec& c, const StudyOptions& options);

/// The study's tasks in run_study's numbering (realisation-major: every primary first).
std::vector<StudyTask> study_tasks(const StudySpec& study, const StudyOptions& options);

/// Solves one task exactly as run_study does (seed, history and frame recording), so that
/// another process (an MPI rank) gives bit-identical results.
RealisationResult run_study_task(const PreparedCase& prepared, int realisation,
                                 const StudyOptions& options,
                                 const std::function<void(long)>& on_step = {});

/// Realisations of one case integrated together (run_realisations) by run_study: at most
/// this many per group. Fixed, so that the grouping does not depend on the thread count.
inline constexpr int kLockstepMembers = 5;

/// The tasks grouped for lockstep: realisations kLockstepMembers * b .. of one case form
/// group b of that case; groups are listed in the order of their first task.
std::vector<std::vector<std::size_t>> lockstep_groups(const std::vector<StudyTask>& tasks);

/// Solves a group of one case's realisations together, each exactly as run_study_task
/// would (seed, history and frame recording; on_step[k], if given, is realisation k's
/// progress).
std::vector<RealisationResult> run_study_group(
    const PreparedCase& prepared, const std::vector<int>& realisations, const StudyOptions& options,
    const std::vector<std::function<void(long)>>& on_step = {});

/// Solves every case and writes DIR. Returns the outcomes for callers that render or test.
StudyResult run_study(const StudySpec& study, const std::filesystem::path& out_dir,
                      const StudyOptions& options);

/// Modal analysis of every case: prints the table, writes DIR/modes.json and VTK mode shapes.
/// `mode_cache`: as StudyOptions::mode_cache.
void run_modal(const StudySpec& study, const std::filesystem::path& out_dir, int vtk_modes = 10,
               const std::filesystem::path& mode_cache = {});

}  // namespace vbi::simulation
