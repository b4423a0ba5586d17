// vbi: vehicle-bridge interaction. Parses the command line, runs one
// subcommand, and turns every error into one line on stderr and the exit code
// of the results contract (0 success, 2 bad input, 1 anything else).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <exception>
#include <string>
#include <vector>

#include "commands.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/core/version.h"

namespace {

// "run, modal, validate and report": the registered names, for the unknown-command message.
std::string command_list(const std::vector<vbi::cli::Command>& commands) {
  std::string out;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    if (i > 0) out += i + 1 == commands.size() ? " and " : ", ";
    out += commands[i].app->get_name();
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vbi;
#if defined(__GLIBC__)
  // Every page a process takes from the kernel is cleared on its first write, and on this
  // project's VMs that costs about 3.8 ms per MB (0.28 GB/s; a page from the page cache maps
  // at 1.4 GB/s), so a run should reuse what it freed rather than ask for new memory. glibc
  // gives blocks over a threshold (at most 32 MB) their own mappings and unmaps them on free,
  // trims freed heap tops, and gives each thread an arena of its own, whose freed blocks the
  // other threads cannot reuse (mallopt(3)). Here every block comes from one heap that keeps
  // what was freed. A cold numbers-only default study took 289-458k page faults and
  // 2.4-3.9 s of system time this way (seven runs), against 850-963k and 6.6-7.4 s (five
  // runs, issue 11); its peak resident size went from 0.91-1.14 to 1.07-1.29 GB. vbi's time
  // loops do not allocate, so one arena costs them no lock traffic.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
  CLI::App app{
      "vbi: vehicles crossing a 3D finite-element bridge over a rough road, rendered off-screen, "
      "compared in an HTML report"};
  app.require_subcommand(1);
  app.fallthrough();  // --quiet and --verbose also after the subcommand
  app.set_version_flag("--version", std::string("vbi ") + kVersion);
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "no progress line, no information messages");
  app.add_flag("-v,--verbose", verbose, "more detail on stderr");

  std::vector<cli::Command> commands;
  for (auto add : cli::all_commands()) commands.push_back(add(app));

  // CLI11 would only say "A subcommand is required" for a mistyped command.
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.empty() || a[0] == '-') continue;
    bool known = false;
    for (const auto& c : commands) known = known || c.app->get_name() == a;
    if (!known) {
      fmt::print(stderr, "vbi: unknown command '{}'; the commands are {} (vbi --help)\n", a,
                 command_list(commands));
      return static_cast<int>(ExitCode::kBadInput);
    }
    break;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : static_cast<int>(ExitCode::kBadInput);
  }
  if (quiet && verbose) {
    fmt::print(stderr, "vbi: --quiet and --verbose exclude each other\n");
    return static_cast<int>(ExitCode::kBadInput);
  }
  log::set_level(quiet ? log::Level::kQuiet : verbose ? log::Level::kVerbose : log::Level::kNormal);

  try {
    for (const auto& c : commands)
      if (*c.app) return c.run();
  } catch (const Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return static_cast<int>(e.exit_code());
  } catch (const std::exception& e) {
    fmt::print(stderr, "vbi: internal error: {}\n", e.what());
    return static_cast<int>(ExitCode::kFailure);
  }
  return static_cast<int>(ExitCode::kFailure);
}
