// vbi run [SCENE] --out DIR: solves every case and writes the results contract's files.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <tuple>

#include "commands.h"
#include "mode_cache_options.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/core/output_folder.h"
#include "vbi/core/output_paths.h"
#include "vbi/media/render_outputs.h"
#include "vbi/render/engine.h"
#include "vbi/render/settings.h"
#include "vbi/report/report.h"
#include "vbi/simulation/scene_input.h"
#include "vbi/simulation/study.h"

#ifdef VBI_HAVE_MPI
#include <unistd.h>

#include "mpi_run.h"
#endif

namespace vbi::cli {

namespace fs = std::filesystem;

namespace {

struct RunArgs {
  std::string scene;  ///< empty: the built-in default study
  fs::path out = "vbi-out";
  bool render = true;
  bool report = true;
  int realisations = 0;
  std::string representation;
  ModeCacheArgs cache;
  int jobs = 0;       ///< 0: every core
  std::string shard;  ///< "K/N", or empty
};

// --shard K/N: 1 <= K <= N.
std::pair<int, int> parse_shard(const std::string& text) {
  int k = 0, n = 0;
  char slash = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &k, &slash, &n, &rest) != 3 || slash != '/' || n < 1 ||
      k < 1 || k > n)
    throw InputError(fmt::format(
        "--shard {}: expected K/N with 1 <= K <= N (shard K of N, e.g. --shard 2/8)", text));
  return {k, n};
}

// The stale files of an earlier run in a folder this run writes too.
bool stale_output(const fs::path& dir, const std::string& file) {
  // Frames of a longer earlier run; vbi's own names only (frames/CASE/frame_NNNNN.png).
  if (*dir.begin() == "frames")
    return file.rfind("frame_", 0) == 0 && file.size() == 15 && file.substr(11) == ".png";
  // Task results of an earlier shard run (tasks/task-NNNNNN.cbor).
  return dir == "tasks" && file.rfind("task-", 0) == 0 && file.size() == 16 &&
         file.substr(11) == ".cbor";
}

// Runs one stage after the solve and gives its wall time with --verbose (bench/study reads it).
template <class Stage>
void timed(const char* name, Stage&& stage) {
  const auto t0 = std::chrono::steady_clock::now();
  stage();
  log::verbose("{} {:.2f} s", name,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

int run(const RunArgs& args) {
#ifdef VBI_HAVE_MPI
  // Under mpirun every rank reads the scene; rank 0 alone reports and writes.
  std::optional<mpi::Session> session;
  if (mpi::launched_by_mpi()) session.emplace();
  if (session && session->rank() > 0) log::set_level(log::Level::kQuiet);
#endif
  fs::path scene = args.scene.empty() ? simulation::default_study_path() : fs::path(args.scene);
  if (args.scene.empty())
    log::info("no scene given: running the built-in arch bridge reinforcement study ({})",
              scene.string());
  auto study = simulation::load_study(scene);
  // The reader rejects unusable names; this backstop keeps a reader bug from writing
  // outside --out.
  for (const auto& c : study.cases)
    if (auto why = path_component_problem(c.name); !why.empty())
      throw Error(
          fmt::format("internal error: case name \"{}\" passed the reader: {}", c.name, why));
  if (args.render) {
    bool frames = false;
    for (const auto& c : study.cases) frames = frames || c.render.enabled;
    // A machine without Mesa learns it now, not after the solve (exit 1, naming the package).
    if (frames) render::require_backend(render::RenderSettings{}.backend);
  }
  // The stages: numbers (simulation), pictures (media), the report that embeds them.
  simulation::StudyOptions options;
  options.render = args.render;
  options.realisations_override = args.realisations;
  options.representation_override = args.representation;
  options.mode_cache = args.cache.dir();
  options.jobs = args.jobs;
  options.scene_display = args.scene.empty() ? "scenes/shenyang-arch/study.toml" : args.scene;
  log::info("{}: {} case{} -> {}", study.title, study.cases.size(),
            study.cases.size() == 1 ? "" : "s", args.out.string());
  if (!args.shard.empty()) {
    std::tie(options.shard_index, options.shard_count) = parse_shard(args.shard);
    // A shard holds task results only: `vbi merge` writes the report of the whole run.
    options.render = false;
  }
#ifdef VBI_HAVE_MPI
  if (session && session->size() > 1) {
    if (!args.shard.empty())
      throw InputError(
          "--shard splits a run for batch schedulers; under mpirun the ranks "
          "share the tasks already: leave --shard out");
    if (session->rank() > 0) {
      session->serve(study, options);
      return 0;
    }
  }
#endif
  // Checked, locked and cleaned before anything is solved; the results appear together.
  std::optional<OutputFolder> folder;
  fs::path shared_cache;  // a mode cache for the MPI ranks when --no-cache left none
  try {
    folder.emplace(args.out);
#ifdef VBI_HAVE_MPI
    if (session && session->size() > 1) {
      if (options.mode_cache.empty()) {
        // Named like a staging folder, so that a killed run's copy is removed by the next.
        shared_cache = folder->root() / fmt::format("{}modes-{}", OutputFolder::kStagingPrefix,
                                                    static_cast<long>(::getpid()));
        options.mode_cache = shared_cache;
      }
      options.executor = session->master(study, options.mode_cache);
      log::info("{} MPI ranks share the tasks", session->size());
    }
#endif
    const auto result = simulation::run_study(study, folder->staging(), options);
    if (!shared_cache.empty()) fs::remove_all(shared_cache);
    if (args.render && args.shard.empty())
      timed("render", [&] { media::render_outputs(folder->staging(), study, result.outcomes); });
    if (args.report && args.shard.empty())
      timed("report", [&] { report::write_report(folder->staging()); });
    folder->commit(stale_output);
  } catch (...) {
#ifdef VBI_HAVE_MPI
    if (session) session->release_workers();
#endif
    std::error_code ec;
    if (!shared_cache.empty()) fs::remove_all(shared_cache, ec);
    throw;
  }
  if (!args.shard.empty())
    log::info("shard {} written to {}; join the shards with `vbi merge`", args.shard,
              args.out.string());
  else
    log::info("results written to {}", args.out.string());
  return 0;
}

}  // namespace

Command add_run_command(CLI::App& parent) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = parent.add_subcommand(
      "run",
      "solve every case of a scene or study and write results, frames, animation and report");
  cmd->add_option("scene", args->scene,
                  "scene or study TOML file (default: the built-in arch bridge study)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", args->out, "output folder")->capture_default_str();
  cmd->add_flag("!--no-render", args->render, "skip frames and animations");
  cmd->add_flag("!--no-report", args->report, "skip report.html");
  cmd->add_option("--realisations", args->realisations,
                  "roughness realisations per case (overrides the scene)")
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--representation", args->representation,
                  "bridge representation (overrides the scene)")
      ->check(CLI::IsMember({"modal", "full"}));
  add_mode_cache_options(*cmd, args->cache);
  cmd->add_option("-j,--jobs", args->jobs,
                  "worker threads for cases and realisations (default: every core); the "
                  "results are the same for any count")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--shard", args->shard,
                  "K/N: solve every N-th task starting at the K-th and write them for `vbi merge` "
                  "(batch array jobs)");
  return {cmd, [args] { return run(*args); }};
}

}  // namespace vbi::cli
