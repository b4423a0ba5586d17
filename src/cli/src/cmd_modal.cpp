// vbi modal SCENE --out DIR: the bridges' natural frequencies and mode shapes.
#include <memory>

#include "commands.h"
#include "mode_cache_options.h"
#include "vbi/core/log.h"
#include "vbi/core/output_folder.h"
#include "vbi/simulation/scene_input.h"
#include "vbi/simulation/study.h"

namespace vbi::cli {

namespace {

struct ModalArgs {
  std::string scene;
  std::filesystem::path out = "vbi-out";
  ModeCacheArgs cache;
};

int run(const ModalArgs& args) {
  auto study = simulation::load_study(args.scene);
  // As vbi run: the folder is checked and locked before the solve, the files are staged and
  // appear together, and a failed run leaves the previous results as they were.
  OutputFolder folder(args.out);
  simulation::run_modal(study, folder.staging(), 10, args.cache.dir());
  folder.commit();
  log::info("modes written to {}", (args.out / "modes.json").string());
  return 0;
}

}  // namespace

Command add_modal_command(CLI::App& parent) {
  auto args = std::make_shared<ModalArgs>();
  auto* cmd = parent.add_subcommand(
      "modal", "modal analysis of the scene's bridge: table, modes.json, VTK mode shapes");
  cmd->add_option("scene", args->scene, "scene or study TOML file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", args->out, "output folder")->capture_default_str();
  add_mode_cache_options(*cmd, args->cache);
  return {cmd, [args] { return run(*args); }};
}

}  // namespace vbi::cli
