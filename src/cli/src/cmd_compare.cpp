// vbi compare REF_DIR NEW_DIR --out DIR: visual regression of two results folders.
// Exit 0 when every image is within tolerance, 1 when one is not, 2 for bad input.
#include <memory>

#include "commands.h"
#include "vbi/core/log.h"
#include "vbi/media/compare.h"

namespace vbi::cli {

namespace fs = std::filesystem;

namespace {

struct CompareArgs {
  fs::path ref, fresh, out = "vbi-compare";
  media::CompareTolerance tol;
};

int run(const CompareArgs& args) {
  const auto report = media::compare_results(args.ref, args.fresh, args.out, args.tol);
  for (const auto& c : report.images)
    if (!c.passed)
      log::info("differs: {} (largest {} / 255, {:.3f} % of pixels)", c.path,
                c.largest_channel_difference, 100 * c.failing_share);
  log::info("{} of {} images outside tolerance; {} and {}", report.failures, report.images.size(),
            (args.out / "compare.json").string(), (args.out / "compare.html").string());
  return report.failures == 0 ? 0 : 1;
}

}  // namespace

Command add_compare_command(CLI::App& parent) {
  auto args = std::make_shared<CompareArgs>();
  auto* cmd = parent.add_subcommand(
      "compare", "compare the frames and stills of two results folders (visual regression)");
  cmd->add_option("ref", args->ref, "reference results folder")->required();
  cmd->add_option("new", args->fresh, "results folder to check")->required();
  cmd->add_option("-o,--out", args->out, "folder for compare.json, compare.html, diff/")
      ->capture_default_str();
  cmd->add_option("--channel-tolerance", args->tol.channel,
                  "a pixel fails when a channel differs by more (0..255)")
      ->capture_default_str()
      ->check(CLI::Range(0, 255));
  cmd->add_option("--share-tolerance", args->tol.share,
                  "an image fails when a larger share of its pixels fails (0..1)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  return {cmd, [args] { return run(*args); }};
}

}  // namespace vbi::cli
