// vbi report DIR: rebuilds DIR/report.html from saved results, without solving.
#include <memory>

#include "commands.h"
#include "vbi/core/log.h"
#include "vbi/report/report.h"

namespace vbi::cli {

namespace {

int run(const std::filesystem::path& dir) {
  report::write_report(dir);
  log::info("report written to {}", (dir / "report.html").string());
  return 0;
}

}  // namespace

Command add_report_command(CLI::App& parent) {
  auto dir = std::make_shared<std::filesystem::path>();
  auto* cmd = parent.add_subcommand(
      "report", "rebuild DIR/report.html from the results in DIR without solving");
  cmd->add_option("dir", *dir, "results folder written by `vbi run`")
      ->required()
      ->check(CLI::ExistingDirectory);
  return {cmd, [dir] { return run(*dir); }};
}

}  // namespace vbi::cli
