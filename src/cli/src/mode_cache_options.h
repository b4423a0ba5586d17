#pragma once
// --cache DIR and --no-cache, shared by `vbi run` and `vbi modal`.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "vbi/fem/mode_cache.h"

namespace vbi::cli {

struct ModeCacheArgs {
  std::string dir_option;  ///< --cache DIR; empty: the default folder
  bool enabled = true;     ///< false with --no-cache
  /// The folder to use, empty for none.
  std::filesystem::path dir() const {
    if (!enabled) return {};
    return dir_option.empty() ? fem::ModeCache::default_dir() : std::filesystem::path(dir_option);
  }
};

inline void add_mode_cache_options(CLI::App& cmd, ModeCacheArgs& args) {
  auto* dir = cmd.add_option("--cache", args.dir_option,
                             "mode cache folder (default $XDG_CACHE_HOME/vbi or ~/.cache/vbi)");
  cmd.add_flag("!--no-cache", args.enabled, "neither read nor store cached modes")->excludes(dir);
}

}  // namespace vbi::cli
