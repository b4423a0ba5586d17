#pragma once
// The subcommands of `vbi`. Each one lives in its own cmd_NAME.cpp and is listed once in
// registry.cpp; main.cpp parses arguments, runs the chosen command and maps errors to exit codes.
#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace vbi::cli {

/// A subcommand as registered on the application: its CLI11 node and what running it does.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  ///< returns the process exit code; errors propagate as exceptions
};

/// Adds one subcommand (its options bound to state the returned action owns).
using AddCommand = Command (*)(CLI::App& parent);

Command add_run_command(CLI::App& parent);
Command add_modal_command(CLI::App& parent);
Command add_validate_command(CLI::App& parent);
Command add_report_command(CLI::App& parent);
Command add_export_command(CLI::App& parent);
Command add_compare_command(CLI::App& parent);
Command add_merge_command(CLI::App& parent);

/// Every subcommand, in the order `vbi --help` lists them.
const std::vector<AddCommand>& all_commands();

}  // namespace vbi::cli
