// vbi export SCENE --format calculix --out DIR: each case's FE model as a CalculiX
// (Abaqus-syntax) input deck DIR/CASE.inp with a *FREQUENCY step, for checking vbi's
// bridge with a second FE program or taking it into other tools (docs/calculix-export.md).
#include <fmt/format.h>

#include <memory>
#include <sstream>

#include "commands.h"
#include "vbi/core/atomic_file.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/fem/calculix.h"
#include "vbi/simulation/scene_input.h"

namespace vbi::cli {

namespace {

struct ExportArgs {
  std::string scene;
  std::string format = "calculix";
  std::filesystem::path out = "vbi-out";
  int modes = 20;
};

int run(const ExportArgs& args) {
  if (args.format != "calculix")
    throw InputError(fmt::format("--format: unknown format '{}' (known: calculix)", args.format));
  if (args.modes < 1) throw InputError("--modes: must be >= 1");
  const auto study = simulation::load_study(args.scene);
  for (const auto& c : study.cases) {
    std::ostringstream deck;
    fem::CalculixOptions o;
    o.modes = args.modes;
    o.heading = fmt::format("vbi export of case '{}' from {}", c.name, args.scene);
    const fem::CalculixDeck d = fem::write_calculix_deck(deck, c.bridge->model, o);
    const auto path = args.out / (c.name + ".inp");
    write_file_atomic(path, deck.str());
    log::info("{}: {} nodes, {} elements", path.string(), d.nodes, d.elements);
    for (const auto& n : d.notes) log::warn("{}: {}", c.name, n);
  }
  return 0;
}

}  // namespace

Command add_export_command(CLI::App& parent) {
  auto args = std::make_shared<ExportArgs>();
  auto* cmd = parent.add_subcommand(
      "export", "writes each case's FE model as a CalculiX input deck (DIR/CASE.inp)");
  cmd->add_option("scene", args->scene, "scene or study TOML file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--format", args->format, "output format (calculix)")->capture_default_str();
  cmd->add_option("-o,--out", args->out, "output folder")->capture_default_str();
  cmd->add_option("--modes", args->modes, "eigenpairs the *FREQUENCY step asks for")
      ->capture_default_str();
  return {cmd, [args] { return run(*args); }};
}

}  // namespace vbi::cli
