#pragma once
// One run's results appear in the output folder together or not at all. The folder is
// locked (flock) for the run, so two runs cannot interleave their files; the run writes
// into a hidden staging folder inside it, and commit() moves the files into place with
// summary.json last. A run that fails or is killed leaves the previous results as they
// were; what a killed run left behind (its staging folder, vbi's temporary files) is
// removed by the next run, which holds the lock and so knows no one else writes there.
#include <filesystem>
#include <functional>
#include <string>

namespace vbi {

class OutputFolder {
 public:
  /// Creates and locks `root`, cleans up after killed runs and makes the staging folder.
  /// Throws InputError (exit 2) when `root` is a file, cannot be created or written, or is
  /// locked by another run.
  explicit OutputFolder(std::filesystem::path root);
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  /// Without commit(): removes the staging folder; the results already in root stay.
  ~OutputFolder();

  const std::filesystem::path& root() const { return root_; }
  /// Where the run writes; same file system as root(), so commit() only renames.
  const std::filesystem::path& staging() const { return staging_; }

  /// Decides which files of an earlier run in root/folder are stale once this run
  /// writes that folder too (e.g. frame_00120.png after a shorter rerun).
  using StalePredicate =
      std::function<bool(const std::filesystem::path& folder, const std::string& file)>;

  /// Moves every staged file into root (replacing older ones), summary.json last, after
  /// removing the stale files of each folder the run wrote. Throws vbi::Error.
  void commit(const StalePredicate& stale = {});

  /// Name prefix of staging folders and the lock file (hidden, vbi's own).
  static constexpr const char* kStagingPrefix = ".vbi-staging-";
  static constexpr const char* kLockName = ".vbi-lock";

 private:
  void clean_after_killed_runs();
  std::filesystem::path root_;
  std::filesystem::path staging_;
  int lock_fd_ = -1;
  bool committed_ = false;
};

/// True for the names temp_name_for() gives (".STEM.tmpPID-K.EXT").
bool is_vbi_temp_name(const std::string& file_name);

}  // namespace vbi
