#include "vbi/core/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <system_error>

#include "vbi/core/error.h"

namespace vbi {

std::filesystem::path temp_name_for(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  // The extension stays last so tools that pick a format from it (ffmpeg) still can.
  auto name = fmt::format(".{}.tmp{}-{}{}", path.stem().string(), static_cast<long>(::getpid()),
                          counter++, path.extension().string());
  return path.parent_path() / name;
}

void commit_temp_file(const std::filesystem::path& temp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw Error(fmt::format("cannot move {} into place: {}", path.string(), ec.message()));
  }
}

namespace {
/// The temporary name for `path`, once its folder exists (made if needed).
std::filesystem::path temp_in_made_folder(const std::filesystem::path& path) {
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec)
      throw Error(
          fmt::format("cannot create folder {}: {}", path.parent_path().string(), ec.message()));
  }
  return temp_name_for(path);
}
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path, bool binary) : path_(std::move(path)) {
  temp_ = temp_in_made_folder(path_);
  out_.open(temp_, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                          : std::ios::out | std::ios::trunc);
  if (!out_) throw Error(fmt::format("cannot write {}", temp_.string()));
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw Error(fmt::format("error while writing {}", path_.string()));
  out_.close();
  commit_temp_file(temp_, path_);
  committed_ = true;
}

namespace {
// O_DIRECT wants buffer addresses, file offsets and lengths in whole logical blocks; 4096
// covers the usual 512 and 4096 byte ones. The staging buffer is a few MB so that each
// write is one large request.
constexpr std::size_t kDirectAlign = 4096;
constexpr std::size_t kStagingBytes = std::size_t{4} << 20;

std::string errno_text() { return std::generic_category().message(errno); }
}  // namespace

UncachedAtomicFile::UncachedAtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  temp_ = temp_in_made_folder(path_);
  const int flags = O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC;
#ifdef O_DIRECT
  fd_ = ::open(temp_.c_str(), flags | O_DIRECT, 0644);
  direct_ = fd_ >= 0;
#endif
  // tmpfs and some others refuse O_DIRECT (EINVAL): a plain buffered file then.
  if (fd_ < 0) fd_ = ::open(temp_.c_str(), flags, 0644);
  if (fd_ < 0) throw Error(fmt::format("cannot write {}: {}", temp_.string(), errno_text()));
  void* p = nullptr;
  if (::posix_memalign(&p, kDirectAlign, kStagingBytes) != 0) {
    ::close(fd_);
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
    throw Error(fmt::format("cannot write {}: out of memory", temp_.string()));
  }
  staging_ = static_cast<unsigned char*>(p);
}

UncachedAtomicFile::~UncachedAtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  std::free(staging_);
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void UncachedAtomicFile::flush_staged(std::size_t bytes) {
  std::size_t done = 0;
  while (done < bytes) {
    const ssize_t n = ::write(fd_, staging_ + done, bytes - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EINVAL && direct_) {
      // The file system opened the file O_DIRECT but refuses this request's alignment:
      // the rest goes buffered, from where it stands.
      const int fl = ::fcntl(fd_, F_GETFL);
      if (fl >= 0 && ::fcntl(fd_, F_SETFL, fl & ~O_DIRECT) == 0) {
        direct_ = false;
        continue;
      }
    }
    if (n <= 0)
      throw Error(fmt::format("error while writing {}: {}", path_.string(), errno_text()));
    done += static_cast<std::size_t>(n);
  }
}

void UncachedAtomicFile::write(const void* data, std::size_t bytes) {
  if (fd_ < 0) throw Error(fmt::format("{} is already committed", path_.string()));
  const auto* p = static_cast<const unsigned char*>(data);
  written_ += bytes;
  while (bytes > 0) {
    const std::size_t take = std::min(bytes, kStagingBytes - staged_);
    std::memcpy(staging_ + staged_, p, take);
    staged_ += take;
    p += take;
    bytes -= take;
    if (staged_ == kStagingBytes) {
      flush_staged(staged_);
      staged_ = 0;
    }
  }
}

void UncachedAtomicFile::commit() {
  if (fd_ < 0) throw Error(fmt::format("{} is already committed", path_.string()));
  if (staged_ > 0) {
    // The last partial block is padded for O_DIRECT, and the file cut back to its length.
    const std::size_t whole =
        direct_ ? (staged_ + kDirectAlign - 1) / kDirectAlign * kDirectAlign : staged_;
    std::memset(staging_ + staged_, 0, whole - staged_);
    flush_staged(whole);
    staged_ = 0;
  }
  if (::ftruncate(fd_, static_cast<off_t>(written_)) != 0 || ::close(fd_) != 0) {
    fd_ = -1;
    throw Error(fmt::format("error while writing {}: {}", path_.string(), errno_text()));
  }
  fd_ = -1;
  commit_temp_file(temp_, path_);
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  AtomicFile file(path, true);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.commit();
}

}  // namespace vbi
