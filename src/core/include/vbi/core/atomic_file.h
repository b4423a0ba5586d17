#pragma once
// Every output file is written under a temporary name in the same folder and
// renamed into place only once complete, so an interrupted run never leaves a
// truncated file that looks whole.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string_view>

namespace vbi {

/// A file being written: write to stream(), then commit(). Destroying it without
/// commit() removes the temporary and leaves any earlier file at `path` untouched.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path, bool binary = false);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ofstream& stream() { return out_; }
  /// Path of the temporary, for writers (libpng, ffmpeg) that need a file name.
  const std::filesystem::path& temp_path() const { return temp_; }
  /// Flushes, checks for write errors and renames into place. Throws vbi::Error.
  void commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// A large binary file written as AtomicFile is (temporary name, rename on commit()), but
/// past the page cache (O_DIRECT, through an aligned staging buffer) where the file system
/// takes it, else buffered. Why: copying a 220 MB mode-cache entry into fresh page-cache
/// pages cost this machine's kernel 0.5-2.8 s of CPU, a direct write 0.02 s (dd, 224 MB).
/// Only for files that are written once and read later by another run.
class UncachedAtomicFile {
 public:
  explicit UncachedAtomicFile(std::filesystem::path path);
  UncachedAtomicFile(const UncachedAtomicFile&) = delete;
  UncachedAtomicFile& operator=(const UncachedAtomicFile&) = delete;
  ~UncachedAtomicFile();

  void write(const void* data, std::size_t bytes);  ///< appends; throws vbi::Error
  /// Writes what is staged, sets the exact length and renames into place. Throws vbi::Error.
  void commit();

 private:
  void flush_staged(std::size_t bytes);  // writes `bytes` (a whole number of blocks)
  std::filesystem::path path_, temp_;
  int fd_ = -1;
  bool direct_ = false;  // the writes bypass the page cache
  bool committed_ = false;
  unsigned char* staging_ = nullptr;
  std::size_t staged_ = 0;     // bytes in staging_
  std::uint64_t written_ = 0;  // bytes given to write()
};

/// Writes `content` to `path` atomically; creates parent folders.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// A temporary name beside `path` (same folder, so rename is atomic) for tools
/// that write a file themselves; call commit_temp_file() once they succeed.
std::filesystem::path temp_name_for(const std::filesystem::path& path);
void commit_temp_file(const std::filesystem::path& temp, const std::filesystem::path& path);

}  // namespace vbi
