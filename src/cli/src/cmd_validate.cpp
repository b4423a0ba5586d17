// vbi validate SCENE: parses and checks a scene without solving it.
#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "vbi/simulation/scene_input.h"

namespace vbi::cli {

namespace {

int run(const std::string& scene) {
  auto study = simulation::load_study(scene);
  fmt::print("{}: valid ({} {}{})\n", scene, study.cases.size(), study.is_study ? "case" : "scene",
             study.cases.size() == 1 ? "" : "s");
  return 0;
}

}  // namespace

Command add_validate_command(CLI::App& parent) {
  auto scene = std::make_shared<std::string>();
  auto* cmd =
      parent.add_subcommand("validate", "parse and check a scene; exit 0 when valid, 2 when not");
  cmd->add_option("scene", *scene, "scene or study TOML file")->required();
  return {cmd, [scene] { return run(*scene); }};
}

}  // namespace vbi::cli
