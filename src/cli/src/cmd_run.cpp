// vbi run [SCENE] --out DIR: solves every case and writes the results contract's files.
#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/core/output_paths.h"
#include "vbi/media/render_outputs.h"
#include "vbi/simulation/outputs.h"
#include "vbi/simulation/scene_input.h"
#include "vbi/simulation/study.h"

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
  int jobs = 0;  ///< 0: every core
};

int run(const RunArgs& args) {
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
  simulation::StudyOptions options;
  options.render = args.render;
  // The report embeds the stills, so it is built after the frames when they are drawn.
  options.report = args.report && !args.render;
  options.realisations_override = args.realisations;
  options.representation_override = args.representation;
  options.jobs = args.jobs;
  options.scene_display = args.scene.empty() ? "scenes/shenyang-arch/study.toml" : args.scene;
  log::info("{}: {} case{} -> {}", study.title, study.cases.size(),
            study.cases.size() == 1 ? "" : "s", args.out.string());
  auto result = simulation::run_study(study, args.out, options);
  if (args.render) {
    media::render_outputs(args.out, study, result.outcomes);
    if (args.report) simulation::build_report(args.out);
  }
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
  cmd->add_option("-j,--jobs", args->jobs,
                  "worker threads for cases and realisations (default: every core); the "
                  "results are the same for any count")
      ->check(CLI::Range(1, 1024));
  return {cmd, [args] { return run(*args); }};
}

}  // namespace vbi::cli
