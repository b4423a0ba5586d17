// vbi merge DIR1 DIR2 ... --out DIR: joins the shard folders of `vbi run --shard K/N` into
// one results folder, the same as a serial run with --no-render (shards carry no frames).
#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "mode_cache_options.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/core/output_folder.h"
#include "vbi/report/report.h"
#include "vbi/simulation/scene_input.h"
#include "vbi/simulation/study.h"
#include "vbi/simulation/task_io.h"

namespace vbi::cli {

namespace fs = std::filesystem;

namespace {

struct MergeArgs {
  std::vector<fs::path> shards;
  fs::path out;
  bool report = true;
  ModeCacheArgs cache;
  int jobs = 0;
};

int run(const MergeArgs& args) {
  const auto first = simulation::read_shard_manifest(args.shards.front());
  // The scene as the shards read it; the shards' fingerprint then proves it is unchanged.
  // The path as given to `vbi run` first (summary.json names each case's scene file so),
  // the absolute path when merging from another folder.
  fs::path scene = first["scene"].get<std::string>();
  if (!fs::exists(scene)) scene = first["scene_path"].get<std::string>();
  const auto study = simulation::load_study(scene);
  simulation::StudyOptions options;
  options.render = first["options"]["render"].get<bool>();
  options.realisations_override = first["options"]["realisations"].get<int>();
  options.representation_override = first["options"]["representation"].get<std::string>();
  options.scene_display = first["scene"].get<std::string>();
  options.mode_cache = args.cache.dir();
  options.jobs = args.jobs;
  options.executor = simulation::shard_reader(args.shards, study, options);
  log::info("{}: merging {} shard{} -> {}", study.title, args.shards.size(),
            args.shards.size() == 1 ? "" : "s", args.out.string());
  OutputFolder folder(args.out);
  // The modal analysis is redone here (from the mode cache when it is shared): the summary
  // and the per-case files need the modes, the shards carry only the task results.
  simulation::run_study(study, folder.staging(), options);
  if (args.report) report::write_report(folder.staging());
  folder.commit();
  log::info("results written to {}", args.out.string());
  return 0;
}

}  // namespace

Command add_merge_command(CLI::App& parent) {
  auto args = std::make_shared<MergeArgs>();
  auto* cmd = parent.add_subcommand(
      "merge", "join the shard folders of `vbi run --shard K/N` into one results folder");
  cmd->add_option("shards", args->shards, "shard folders (every shard of one run)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("-o,--out", args->out, "output folder")->required();
  cmd->add_flag("!--no-report", args->report, "skip report.html");
  add_mode_cache_options(*cmd, args->cache);
  cmd->add_option("-j,--jobs", args->jobs, "worker threads for the modal analysis and outputs")
      ->check(CLI::Range(1, 1024));
  return {cmd, [args] { return run(*args); }};
}

}  // namespace vbi::cli
