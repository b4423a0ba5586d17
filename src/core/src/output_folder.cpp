#include "vbi/core/output_folder.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <iterator>
#include <system_error>
#include <vector>

#include "vbi/core/error.h"
#include "vbi/core/output_paths.h"

namespace vbi {

namespace fs = std::filesystem;

bool is_vbi_temp_name(const std::string& name) {
  // ".STEM.tmpPID-K.EXT" or ".STEM.tmpPID-K" (see temp_name_for in atomic_file.cpp).
  if (name.size() < 8 || name[0] != '.') return false;
  for (std::size_t at = name.find(".tmp", 1); at != std::string::npos;
       at = name.find(".tmp", at + 1)) {
    std::size_t i = at + 4, digits = 0;
    while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i]))) ++i, ++digits;
    if (digits == 0 || i >= name.size() || name[i] != '-') continue;
    std::size_t j = i + 1, k_digits = 0;
    while (j < name.size() && std::isdigit(static_cast<unsigned char>(name[j]))) ++j, ++k_digits;
    if (k_digits > 0 && (j == name.size() || name[j] == '.')) return true;
  }
  return false;
}

OutputFolder::OutputFolder(fs::path root) : root_(std::move(root)) {
  std::error_code ec;
  const auto st = fs::status(root_, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError(fmt::format("--out {}: exists and is not a folder", root_.string()));
  fs::create_directories(root_, ec);
  if (ec)
    throw InputError(
        fmt::format("--out {}: cannot create the folder: {}", root_.string(), ec.message()));
  const fs::path lock = root_ / kLockName;
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0)
    throw InputError(fmt::format("--out {}: cannot write in the folder: {}", root_.string(),
                                 std::strerror(errno)));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (err == EWOULDBLOCK)
      throw InputError(fmt::format(
          "--out {}: another vbi run is writing there; wait for it or choose another --out",
          root_.string()));
    throw InputError(
        fmt::format("--out {}: cannot lock the folder: {}", root_.string(), std::strerror(err)));
  }
  clean_after_killed_runs();
  staging_ = root_ / fmt::format("{}{}", kStagingPrefix, static_cast<long>(::getpid()));
  fs::create_directory(staging_, ec);
  if (ec)
    throw InputError(
        fmt::format("--out {}: cannot write in the folder: {}", root_.string(), ec.message()));
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (!committed_ && !staging_.empty()) fs::remove_all(staging_, ec);
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

void OutputFolder::clean_after_killed_runs() {
  // We hold the lock: every staging folder and temporary here belongs to a dead run.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root_, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(kStagingPrefix, 0) == 0 && e.symlink_status().type() == fs::file_type::directory)
      fs::remove_all(e.path(), ec);
  }
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(root_, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const auto type = it->symlink_status().type();
    if (type != fs::file_type::directory && is_vbi_temp_name(it->path().filename().string()))
      stale.push_back(it->path());
  }
  for (const auto& p : stale) fs::remove(p, ec);
}

void OutputFolder::commit(const StalePredicate& stale) {
  std::vector<fs::path> files;  // relative to staging
  std::vector<fs::path> folders;
  for (auto it = fs::recursive_directory_iterator(staging_);
       it != fs::recursive_directory_iterator(); ++it) {
    const fs::path rel = it->path().lexically_relative(staging_);
    if (it->symlink_status().type() == fs::file_type::directory)
      folders.push_back(rel);
    else
      files.push_back(rel);
  }
  if (stale) {
    for (const auto& folder : folders) {
      const fs::path dest = path_inside(root_, folder);
      std::error_code ec;
      if (fs::symlink_status(dest, ec).type() != fs::file_type::directory) continue;
      for (const auto& e : fs::directory_iterator(dest)) {
        if (e.symlink_status().type() == fs::file_type::directory) continue;
        const std::string name = e.path().filename().string();
        if (!fs::exists(fs::symlink_status(staging_ / folder / name)) && stale(folder, name))
          fs::remove(e.path());
      }
    }
  }
  // A top-level folder the destination does not have yet moves in whole: one rename
  // instead of a folder made there, a rename per file and the emptied folder removed
  // here (making and deleting folders was a twentieth of a small run's time, issue 11).
  std::vector<fs::path> moved;
  for (const auto& folder : folders) {
    if (std::distance(folder.begin(), folder.end()) != 1) continue;
    const fs::path dest = path_inside(root_, folder);
    std::error_code ec;
    if (fs::symlink_status(dest, ec).type() != fs::file_type::not_found) continue;
    fs::rename(staging_ / folder, dest, ec);
    if (!ec) moved.push_back(folder);
  }
  auto under_moved = [&](const fs::path& rel) {
    return std::find(moved.begin(), moved.end(), *rel.begin()) != moved.end();
  };
  files.erase(std::remove_if(files.begin(), files.end(), under_moved), files.end());
  // The index last: a reader that finds the new summary.json finds the files it names.
  auto last = [](const fs::path& p) {
    return p == "summary.json" ? 2 : p == "report.html" ? 1 : 0;
  };
  std::stable_sort(files.begin(), files.end(),
                   [&](const fs::path& a, const fs::path& b) { return last(a) < last(b); });
  for (const auto& rel : files) {
    const fs::path dest = path_inside(root_, rel);
    std::error_code ec;
    fs::create_directories(dest.parent_path(), ec);
    if (fs::is_directory(fs::symlink_status(dest, ec)))
      throw Error(fmt::format("cannot write {}: a folder is in the way", dest.string()));
    fs::rename(staging_ / rel, dest, ec);
    if (ec) throw Error(fmt::format("cannot move {} into place: {}", dest.string(), ec.message()));
  }
  committed_ = true;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

}  // namespace vbi
