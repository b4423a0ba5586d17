// vbi validate SCENE: parses and checks a scene without solving it.
#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "vbi/simulation/scene_input.h"
#include "vbi/simulation/work_estimate.h"

namespace vbi::cli {

namespace {

int run(const std::string& scene) {
  auto study = simulation::load_study(scene);
  fmt::print("{}: valid ({} {}{})\n", scene, study.cases.size(), study.is_study ? "case" : "scene",
             study.cases.size() == 1 ? "" : "s");
  if (!study.sweep_dimensions.empty()) {
    // The size of the sweep before anything is solved: cases, crossings (one per
    // realisation of each case) and the work estimate of vbi/simulation/work_estimate.h.
    std::size_t points = 1;
    std::string dims;
    for (const auto& [key, values] : study.sweep_dimensions) {
      points *= values.size();
      dims += fmt::format("{}{} {}", dims.empty() ? "" : " x ", values.size(), key);
    }
    double crossings = 0, work = 0, steps = 0;
    bool lower_bound = false;
    for (const auto& c : study.cases) {
      const auto e = simulation::estimate_work(c);
      const double n = std::max(1, c.monte_carlo.realisations);
      crossings += n;
      steps += e.steps * n;
      work += e.total;
      lower_bound = lower_bound || e.lower_bound;
    }
    fmt::print(
        "sweep: {} base case{} x {} point{} ({}) = {} cases, {:.0f} crossings\n"
        "work: {}{:.3g} time steps, {}{:.3g} DOF-steps{}\n",
        study.sweep_base_cases.size(), study.sweep_base_cases.size() == 1 ? "" : "s", points,
        points == 1 ? "" : "s", dims, study.cases.size(), crossings, lower_bound ? ">= " : "",
        steps, lower_bound ? ">= " : "", work,
        lower_bound ? " (a lower bound: the modal analysis fixes the step)" : "");
  }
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
