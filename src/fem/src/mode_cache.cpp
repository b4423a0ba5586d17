#include "vbi/fem/mode_cache.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include "vbi/core/atomic_file.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/fem/modal.h"
#include "vbi/linsolve/compressed.h"

namespace vbi::fem {
namespace {

// Bump when the entry layout or the meaning of the stored pairs changes.
// 2: post-processed results (sign fixed, full-DOF shapes DOF-major in checksummed
// blocks, effective masses, dominant directions, per-mode translation bounds).
constexpr std::uint32_t kFormatVersion = 2;
constexpr std::array<char, 8> kMagic = {'V', 'B', 'I', 'M', 'O', 'D', 'E', 'S'};

/// Two independent 64-bit lanes over 8-byte words, each step a multiply and an
/// xor-shift (the finaliser of SplitMix64, Steele, Lea and Flood, OOPSLA 2014): a
/// non-cryptographic 128-bit content hash, enough to tell inputs apart by accident,
/// not to resist an adversary (the cache is the user's own folder).
class Hash128 {
 public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= size; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, p + i, 8);
      word(w);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, p + i, size - i);
    word(tail ^ (static_cast<std::uint64_t>(size - i) << 56));
    length_ += size;
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  /// Streaming form of bytes() for data that arrives in pieces, each a whole number of
  /// 8-byte words: words(p1, n1); words(p2, n2); ...; end_words() hashes exactly as one
  /// bytes() call over the concatenation (whose empty tail is the word 0).
  void words(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i + 8 <= size; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, p + i, 8);
      word(w);
    }
    length_ += size;
  }
  void end_words() { word(0); }
  std::array<std::uint64_t, 2> digest() const {
    return {mix(a_ ^ length_), mix(b_ ^ (length_ * 0x9e3779b97f4a7c15ULL))};
  }

 private:
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  void word(std::uint64_t w) {
    a_ = mix(a_ ^ w) + 0x9e3779b97f4a7c15ULL;
    b_ = mix(b_ + (w ^ 0xd6e8feb86659fd93ULL)) ^ (b_ >> 17);
  }
  std::uint64_t a_ = 0x243f6a8885a308d3ULL, b_ = 0x13198a2e03707344ULL;
  std::uint64_t length_ = 0;
};

void hash_sparse(Hash128& h, const Eigen::SparseMatrix<double>& A_in) {
  Eigen::SparseMatrix<double> storage;
  const Eigen::SparseMatrix<double>* A = &linsolve::compressed(A_in, storage);
  h.value(static_cast<std::int64_t>(A->rows()));
  h.value(static_cast<std::int64_t>(A->cols()));
  h.value(static_cast<std::int64_t>(A->nonZeros()));
  h.bytes(A->outerIndexPtr(), sizeof(int) * static_cast<std::size_t>(A->outerSize() + 1));
  h.bytes(A->innerIndexPtr(), sizeof(int) * static_cast<std::size_t>(A->nonZeros()));
  h.bytes(A->valuePtr(), sizeof(double) * static_cast<std::size_t>(A->nonZeros()));
}

// Entry layout (format 2), all little-endian as written by this machine:
//   Header (96 bytes)
//   table: values[m], effective_mass[m x 6], total_mass[3], max_translation[m],
//          dominant int32[m] (zero-padded to 8 bytes), block checksums uint64[blocks]
//   table checksum uint64 (over the header and the table)
//   shapes: full DOFs x m doubles, DOF-major (one DOF's m values contiguous), in blocks of
//          block_dofs DOFs, each block's checksum in the table.
// A reader checks the file size and the table on open, and each block it reads: a partial
// read (only the rows a run needs) is still verified.
struct Header {
  std::array<char, 8> magic;
  std::uint32_t version;
  std::uint32_t reserved;
  char key[32];
  std::int64_t full_dofs;
  std::int64_t reduced_dofs;
  std::int64_t modes;
  std::int64_t block_dofs;
  std::int64_t blocks;
  std::int64_t reserved2;
};
static_assert(sizeof(Header) == 96);

// One node (6 DOFs) per block: about 67 kB at 1,400 modes. The arch's deck-line nodes are
// spread through the node numbering, so larger blocks would be read mostly for one node
// (4-node blocks read 2.4 x the rows a numbers-only run keeps); the checksum table stays
// small (27 kB for 3,400 nodes). Readers take the block size from the header.
constexpr std::int64_t kBlockDofs = 6;

std::size_t table_bytes(std::size_t modes, std::size_t blocks) {
  const std::size_t dominant = (4 * modes + 7) / 8 * 8;
  return sizeof(double) * (modes * 8 + 3) + dominant + sizeof(std::uint64_t) * blocks;
}

/// Checksum of one shape block (bytes a multiple of 8). Four independent lanes over 32-byte
/// stripes, each step acc = rotl(acc + w * P2, 31) * P1 (the accumulator round of xxHash64,
/// Y. Collet, xxHash specification, with its primes P1, P2), so the lanes proceed in
/// parallel: a warm run checks every block it reads at memory speed. The lanes, the block
/// index and any words past the last stripe are then folded through Hash128.
std::uint64_t block_sum(std::int64_t block, const void* data, std::size_t bytes) {
  constexpr std::uint64_t kP1 = 0x9E3779B185EBCA87ULL, kP2 = 0xC2B2AE3D27D4EB4FULL;
  auto round = [](std::uint64_t acc, std::uint64_t w) {
    acc += w * kP2;
    acc = (acc << 31) | (acc >> 33);
    return acc * kP1;
  };
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint64_t lane[4] = {kP1 + kP2, kP2, 0, 0 - kP1};
  std::size_t i = 0;
  for (; i + 32 <= bytes; i += 32) {
    std::uint64_t w[4];
    std::memcpy(w, p + i, 32);
    for (int k = 0; k < 4; ++k) lane[k] = round(lane[k], w[k]);
  }
  Hash128 h;
  h.value(block);
  h.words(lane, sizeof lane);
  h.words(p + i, bytes - i);
  h.end_words();
  return h.digest()[0];
}

/// Appends raw bytes of a value or array to a byte buffer.
void put(std::vector<char>& out, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const char*>(data);
  out.insert(out.end(), p, p + bytes);
}

}  // namespace

ModeCache::ModeCache(std::filesystem::path dir) : dir_(std::move(dir)) {}

std::filesystem::path ModeCache::default_dir() {
  // XDG Base Directory Specification 0.8: a relative $XDG_CACHE_HOME is invalid and
  // is ignored.
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    std::filesystem::path p(xdg);
    if (p.is_absolute()) return p / "vbi";
  }
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "vbi";
  return {};
}

namespace {

std::string versioned_key(std::uint32_t version, const Eigen::SparseMatrix<double>& K,
                          const Eigen::SparseMatrix<double>& M, const std::string& request) {
  Hash128 h;
  h.value(version);
  hash_sparse(h, K);
  hash_sparse(h, M);
  h.value(static_cast<std::uint64_t>(request.size()));
  h.bytes(request.data(), request.size());
  const auto d = h.digest();
  return fmt::format("{:016x}{:016x}", d[0], d[1]);
}

/// Format 1's header: sizes of the raw pairs.
struct Header1 {
  std::array<char, 8> magic;
  std::uint32_t version;
  std::uint32_t reserved;
  char key[32];
  std::int64_t rows;
  std::int64_t modes;
};
static_assert(sizeof(Header1) == 64);

}  // namespace

std::string ModeCache::key(const Eigen::SparseMatrix<double>& K,
                           const Eigen::SparseMatrix<double>& M, const std::string& request) {
  return versioned_key(kFormatVersion, K, M, request);
}

std::string ModeCache::format1_key(const Eigen::SparseMatrix<double>& K,
                                   const Eigen::SparseMatrix<double>& M,
                                   const std::string& request) {
  return versioned_key(1, K, M, request);
}

std::optional<ModeCache::Format1Pairs> ModeCache::load_format1(const std::string& key) const {
  const std::filesystem::path path = path_of(key);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  auto bad = [&](const char* why) -> std::optional<Format1Pairs> {
    log::warn("mode cache entry {} (format 1) is unusable ({}); the modes are computed again",
              path.string(), why);
    return std::nullopt;
  };
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  if (ec) return bad("cannot be read");
  std::ifstream in(path, std::ios::binary);
  Header1 h;
  if (!in || file_size < sizeof h + sizeof(std::uint64_t) ||
      !in.read(reinterpret_cast<char*>(&h), sizeof h))
    return bad("truncated");
  if (h.magic != kMagic || h.version != 1) return bad("unknown format");
  if (std::string(h.key, 32) != key) return bad("holds another key");
  if (h.rows < 0 || h.modes < 0 || h.rows > (std::int64_t{1} << 31) ||
      h.modes > (std::int64_t{1} << 31))
    return bad("bad dimensions");
  const auto rows = static_cast<std::size_t>(h.rows), modes = static_cast<std::size_t>(h.modes);
  const std::size_t value_bytes = sizeof(double) * modes, vector_bytes = value_bytes * rows;
  if (file_size != sizeof h + value_bytes + vector_bytes + sizeof(std::uint64_t))
    return bad("truncated or oversized");
  Format1Pairs p;
  p.values.resize(h.modes);
  p.vectors.resize(h.rows, h.modes);
  std::uint64_t stored = 0;
  if (!in.read(reinterpret_cast<char*>(p.values.data()),
               static_cast<std::streamsize>(value_bytes)) ||
      !in.read(reinterpret_cast<char*>(p.vectors.data()),
               static_cast<std::streamsize>(vector_bytes)) ||
      !in.read(reinterpret_cast<char*>(&stored), sizeof stored))
    return bad("truncated");
  Hash128 sum;
  sum.words(&h, sizeof h);
  sum.words(p.values.data(), value_bytes);
  sum.words(p.vectors.data(), vector_bytes);
  sum.end_words();
  if (stored != sum.digest()[0]) return bad("checksum mismatch");
  return p;
}

void ModeCache::store_format1(const std::string& key, const Format1Pairs& pairs) const {
  std::filesystem::create_directories(dir_);
  Header1 h{};
  h.magic = kMagic;
  h.version = 1;
  std::memcpy(h.key, key.data(), std::min<std::size_t>(key.size(), 32));
  h.rows = pairs.vectors.rows();
  h.modes = pairs.values.size();
  const std::size_t value_bytes = sizeof(double) * static_cast<std::size_t>(h.modes);
  const std::size_t vector_bytes = value_bytes * static_cast<std::size_t>(h.rows);
  Hash128 sum;
  sum.words(&h, sizeof h);
  sum.words(pairs.values.data(), value_bytes);
  sum.words(pairs.vectors.data(), vector_bytes);
  sum.end_words();
  const std::uint64_t digest = sum.digest()[0];
  AtomicFile file(path_of(key), true);
  file.stream().write(reinterpret_cast<const char*>(&h), sizeof h);
  file.stream().write(reinterpret_cast<const char*>(pairs.values.data()),
                      static_cast<std::streamsize>(value_bytes));
  file.stream().write(reinterpret_cast<const char*>(pairs.vectors.data()),
                      static_cast<std::streamsize>(vector_bytes));
  file.stream().write(reinterpret_cast<const char*>(&digest), sizeof digest);
  file.commit();
}

std::filesystem::path ModeCache::path_of(const std::string& key) const {
  return dir_ / (key + ".modes");
}

int ModeCache::block_dofs() { return static_cast<int>(kBlockDofs); }

/// One descriptor for the header, the table and the shapes, so they all come from the same
/// file even if another run renames a new entry over the path meanwhile.
struct ModeCache::Entry::File {
  int fd = -1;
  std::size_t size = 0;
  void* base = MAP_FAILED;
  bool map_tried = false;
  File() = default;
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File() {
    if (base != MAP_FAILED) ::munmap(base, size);
    if (fd >= 0) ::close(fd);
  }
  /// Exactly `bytes` at `offset`, or false.
  bool read_at(std::uint64_t offset, void* dst, std::size_t bytes) const {
    auto* p = static_cast<char*>(dst);
    while (bytes > 0) {
      const ssize_t got = ::pread(fd, p, bytes, static_cast<off_t>(offset));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return false;
      p += got;
      offset += static_cast<std::uint64_t>(got);
      bytes -= static_cast<std::size_t>(got);
    }
    return true;
  }
  /// The whole file mapped read-only, or nullptr where it cannot be (the caller reads).
  const unsigned char* mapping() {
    if (!map_tried) {
      map_tried = true;
      base = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    }
    return base == MAP_FAILED ? nullptr : static_cast<const unsigned char*>(base);
  }
};

ModeCache::Entry::Entry(Entry&&) noexcept = default;
ModeCache::Entry& ModeCache::Entry::operator=(Entry&&) noexcept = default;
ModeCache::Entry::~Entry() = default;

std::optional<ModeCache::Entry> ModeCache::open(const std::string& key) const {
  const std::filesystem::path path = path_of(key);
  auto bad = [&](const char* why) -> std::optional<Entry> {
    log::warn("mode cache entry {} is unusable ({}); the modes are computed again", path.string(),
              why);
    return std::nullopt;
  };
  auto file = std::make_shared<Entry::File>();
  file->fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (file->fd < 0) {
    if (errno == ENOENT) return std::nullopt;
    return bad("cannot be read");
  }
  struct stat st {};
  if (::fstat(file->fd, &st) != 0 || !S_ISREG(st.st_mode)) return bad("cannot be read");
  file->size = static_cast<std::size_t>(st.st_size);
  const std::uintmax_t file_size = file->size;
  Header h;
  if (file_size < sizeof h || !file->read_at(0, &h, sizeof h)) return bad("truncated");
  if (h.magic != kMagic || h.version != kFormatVersion) return bad("unknown format");
  if (std::string(h.key, 32) != key) return bad("holds another key");
  constexpr std::int64_t kLimit = std::int64_t{1} << 31;
  if (h.full_dofs < 0 || h.reduced_dofs < 0 || h.modes < 0 || h.full_dofs > kLimit ||
      h.reduced_dofs > kLimit || h.modes > kLimit || h.block_dofs < 1 || h.block_dofs > kLimit ||
      h.blocks != (h.full_dofs + h.block_dofs - 1) / h.block_dofs)
    return bad("bad dimensions");
  const auto modes = static_cast<std::size_t>(h.modes), blocks = static_cast<std::size_t>(h.blocks);
  const std::size_t tbytes = table_bytes(modes, blocks);
  const std::size_t shape_bytes = sizeof(double) * modes * static_cast<std::size_t>(h.full_dofs);
  if (file_size != sizeof h + tbytes + sizeof(std::uint64_t) + shape_bytes)
    return bad("truncated or oversized");
  std::vector<char> table(tbytes);
  std::uint64_t stored = 0;
  if (!file->read_at(sizeof h, table.data(), tbytes) ||
      !file->read_at(sizeof h + tbytes, &stored, sizeof stored))
    return bad("truncated");
  Hash128 sum;
  sum.words(&h, sizeof h);
  sum.words(table.data(), tbytes);
  sum.end_words();
  if (stored != sum.digest()[0]) return bad("checksum mismatch in the mode table");

  Entry e;
  e.path_ = path;
  e.file_ = std::move(file);
  e.full_dofs_ = static_cast<int>(h.full_dofs);
  e.reduced_dofs_ = static_cast<int>(h.reduced_dofs);
  e.block_dofs_ = static_cast<int>(h.block_dofs);
  e.shapes_offset_ = sizeof h + tbytes + sizeof(std::uint64_t);
  ModeTable& t = e.table_;
  const char* p = table.data();
  auto take = [&](void* dst, std::size_t bytes) {
    std::memcpy(dst, p, bytes);
    p += bytes;
  };
  t.values.resize(h.modes);
  take(t.values.data(), sizeof(double) * modes);
  t.effective_mass.resize(h.modes, 6);
  take(t.effective_mass.data(), sizeof(double) * modes * 6);
  take(t.total_mass.data(), sizeof(double) * 3);
  t.max_translation.resize(h.modes);
  take(t.max_translation.data(), sizeof(double) * modes);
  t.dominant.resize(modes);
  take(t.dominant.data(), sizeof(std::int32_t) * modes);
  p += (4 * modes + 7) / 8 * 8 - 4 * modes;
  e.block_sums_.resize(blocks);
  take(e.block_sums_.data(), sizeof(std::uint64_t) * blocks);
  for (const std::int32_t d : t.dominant)
    if (d < 0 || d > 3) return bad("bad mode table");
  return e;
}

bool ModeCache::Entry::block_sound(int block, const double* data) const {
  const auto m = static_cast<std::size_t>(modes());
  const int dofs = std::min(full_dofs_, (block + 1) * block_dofs_) - block * block_dofs_;
  if (block_sum(block, data, sizeof(double) * static_cast<std::size_t>(dofs) * m) ==
      block_sums_[static_cast<std::size_t>(block)])
    return true;
  log::warn(
      "mode cache entry {} is unusable (checksum mismatch in block {}); the modes are computed "
      "again",
      path_.string(), block);
  return false;
}

bool ModeCache::Entry::read_rows(const std::vector<int>& dofs, int modes, Eigen::MatrixXd& out) {
  const auto m = static_cast<std::size_t>(this->modes());
  if (modes < 0 || modes > this->modes()) throw Error("mode cache: more modes asked than stored");
  out.resize(modes, static_cast<Eigen::Index>(dofs.size()));
  // The requested DOFs in file order, each with its column of `out`.
  std::vector<std::pair<int, Eigen::Index>> order;
  order.reserve(dofs.size());
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    if (dofs[k] < 0 || dofs[k] >= full_dofs_) throw Error("mode cache: DOF out of range");
    order.emplace_back(dofs[k], static_cast<Eigen::Index>(k));
  }
  std::sort(order.begin(), order.end());
  const std::size_t block_doubles = static_cast<std::size_t>(block_dofs_) * m;
  // Runs of consecutive needed blocks are read at once, up to kRun blocks (a few MB).
  constexpr int kRun = 16;
  std::vector<double> buffer;
  std::size_t next = 0, blocks_read = 0;
  while (next < order.size()) {
    const int first = order[next].first / block_dofs_;
    int last = first;  // inclusive
    for (std::size_t j = next; j < order.size(); ++j) {
      const int b = order[j].first / block_dofs_;
      if (b > last + 1 || b - first >= kRun) break;
      last = b;
    }
    const int first_dof = first * block_dofs_;
    const int end_dof = std::min(full_dofs_, (last + 1) * block_dofs_);
    const std::size_t count = static_cast<std::size_t>(end_dof - first_dof) * m;
    buffer.resize(count);
    if (!file_->read_at(shapes_offset_ + sizeof(double) * static_cast<std::size_t>(first_dof) * m,
                        buffer.data(), sizeof(double) * count)) {
      log::warn("mode cache entry {} is unusable (truncated block); the modes are computed again",
                path_.string());
      return false;
    }
    blocks_read += static_cast<std::size_t>(last - first + 1);
    for (int b = first; b <= last; ++b) {
      const std::size_t offset = static_cast<std::size_t>(b - first) * block_doubles;
      if (!block_sound(b, buffer.data() + offset)) return false;
    }
    for (; next < order.size() && order[next].first < end_dof; ++next) {
      const double* row =
          buffer.data() + static_cast<std::size_t>(order[next].first - first_dof) * m;
      out.col(order[next].second) = Eigen::Map<const Eigen::VectorXd>(row, modes);
    }
  }
  log::verbose("mode cache: {} of {} DOFs' rows read from {} of {} blocks ({:.1f} MB)", dofs.size(),
               full_dofs_, blocks_read, block_sums_.size(),
               1e-6 * static_cast<double>(blocks_read * block_doubles * sizeof(double)));
  return true;
}

bool ModeCache::Entry::map_rows(const std::vector<int>& dofs, int modes, ModeRows& out) {
  if (modes < 0 || modes > this->modes()) throw Error("mode cache: more modes asked than stored");
  for (const int dof : dofs)
    if (dof < 0 || dof >= full_dofs_) throw Error("mode cache: DOF out of range");
  const unsigned char* base = file_->mapping();
  if (base == nullptr) {
    // A file system without mmap: the rows are read and owned, column k for dofs[k].
    Eigen::MatrixXd by_dof;
    if (!read_rows(dofs, modes, by_dof)) return false;
    out = ModeRows();
    out.column = ModeRows::columns_in_order(full_dofs_, dofs);
    out.own(std::move(by_dof));
    return true;
  }
  const auto m = static_cast<std::size_t>(this->modes());
  const auto bd = static_cast<std::size_t>(block_dofs_);
  const auto* shapes = reinterpret_cast<const double*>(base + shapes_offset_);
  std::vector<int> blocks;
  blocks.reserve(dofs.size());
  for (const int dof : dofs) blocks.push_back(dof / block_dofs_);
  std::sort(blocks.begin(), blocks.end());
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  // Read-ahead of each run of consecutive blocks (a no-op for pages already in memory),
  // before the checksums touch them one page at a time.
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  for (std::size_t i = 0; i < blocks.size();) {
    std::size_t j = i + 1;
    while (j < blocks.size() && blocks[j] == blocks[j - 1] + 1) ++j;
    const std::size_t begin =
        shapes_offset_ + sizeof(double) * m * bd * static_cast<std::size_t>(blocks[i]);
    const std::size_t end =
        std::min(file_->size, shapes_offset_ + sizeof(double) * m * bd *
                                                   static_cast<std::size_t>(blocks[j - 1] + 1));
    const std::size_t first_page = begin / page * page;
    ::madvise(const_cast<unsigned char*>(base) + first_page, end - first_page, MADV_WILLNEED);
    i = j;
  }
  checked_.resize(block_sums_.size(), false);
  std::size_t newly_checked = 0;
  for (const int b : blocks) {
    const auto ub = static_cast<std::size_t>(b);
    if (checked_[ub]) continue;
    if (!block_sound(b, shapes + ub * bd * m)) return false;
    checked_[ub] = true;
    ++newly_checked;
  }
  out = ModeRows();
  out.column.assign(static_cast<std::size_t>(full_dofs_), -1);
  for (const int dof : dofs) out.column[static_cast<std::size_t>(dof)] = dof;
  // The aliasing pointer keeps the open file and its mapping alive with the rows.
  out.view(std::shared_ptr<const void>(file_, shapes), shapes, modes, full_dofs_,
           static_cast<Eigen::Index>(m));
  log::verbose("mode cache: {} of {} DOFs' rows mapped from {} of {} blocks ({} checked now)",
               dofs.size(), full_dofs_, blocks.size(), block_sums_.size(), newly_checked);
  return true;
}

void ModeCache::store(const std::string& key, const ModeTable& table,
                      const Eigen::MatrixXd& shapes_full, int reduced_dofs) const {
  ShapeSource source;
  source.full_dofs = shapes_full.rows();
  source.modes = shapes_full.cols();
  source.rows = [&](Eigen::Index d0, Eigen::Index d1, double* block) {
    const Eigen::Index nm = shapes_full.cols();
    for (Eigen::Index d = d0; d < d1; ++d)
      for (Eigen::Index k = 0; k < nm; ++k) block[(d - d0) * nm + k] = shapes_full(d, k);
  };
  store(key, table, source, reduced_dofs);
}

void ModeCache::store(const std::string& key, const ModeTable& table, const ShapeSource& shapes,
                      int reduced_dofs) const {
  try {
    const Eigen::Index nm = table.values.size();
    if (shapes.modes != nm || table.effective_mass.rows() != nm ||
        table.max_translation.size() != nm ||
        static_cast<Eigen::Index>(table.dominant.size()) != nm)
      throw Error("inconsistent modal result");
    std::filesystem::create_directories(dir_);
    Header h{};
    h.magic = kMagic;
    h.version = kFormatVersion;
    std::memcpy(h.key, key.data(), std::min<std::size_t>(key.size(), 32));
    h.full_dofs = shapes.full_dofs;
    h.reduced_dofs = reduced_dofs;
    h.modes = nm;
    h.block_dofs = kBlockDofs;
    h.blocks = (h.full_dofs + kBlockDofs - 1) / kBlockDofs;
    const auto modes = static_cast<std::size_t>(nm);
    const auto full = static_cast<std::size_t>(h.full_dofs);

    // The shapes DOF-major, one block at a time (no file-sized staging copy): a first pass
    // for the checksums the table holds, a second to write.
    std::vector<double> block;
    auto gather = [&](std::int64_t b) -> std::size_t {
      const std::size_t d0 = static_cast<std::size_t>(b * kBlockDofs);
      const std::size_t d1 = std::min(full, static_cast<std::size_t>((b + 1) * kBlockDofs));
      block.resize((d1 - d0) * modes);
      shapes.rows(static_cast<Eigen::Index>(d0), static_cast<Eigen::Index>(d1), block.data());
      return sizeof(double) * block.size();
    };
    std::vector<std::uint64_t> sums(static_cast<std::size_t>(h.blocks));
    for (std::int64_t b = 0; b < h.blocks; ++b) {
      const std::size_t bytes = gather(b);
      sums[static_cast<std::size_t>(b)] = block_sum(b, block.data(), bytes);
    }
    std::vector<char> t;
    t.reserve(table_bytes(modes, sums.size()));
    put(t, table.values.data(), sizeof(double) * modes);
    put(t, table.effective_mass.data(), sizeof(double) * modes * 6);
    put(t, table.total_mass.data(), sizeof(double) * 3);
    put(t, table.max_translation.data(), sizeof(double) * modes);
    put(t, table.dominant.data(), sizeof(std::int32_t) * modes);
    t.resize(t.size() + (4 * modes + 7) / 8 * 8 - 4 * modes, 0);
    put(t, sums.data(), sizeof(std::uint64_t) * sums.size());
    Hash128 sum;
    sum.words(&h, sizeof h);
    sum.words(t.data(), t.size());
    sum.end_words();
    const std::uint64_t digest = sum.digest()[0];

    // Past the page cache: the entry is read by later runs, and on this machine copying
    // 220 MB into fresh page-cache pages cost up to 2.8 s of kernel time per bridge.
    UncachedAtomicFile file(path_of(key));
    file.write(&h, sizeof h);
    file.write(t.data(), t.size());
    file.write(&digest, sizeof digest);
    for (std::int64_t b = 0; b < h.blocks; ++b) {
      const std::size_t bytes = gather(b);
      file.write(block.data(), bytes);
    }
    file.commit();
  } catch (const std::exception& e) {
    log::warn("could not store modes in the cache {}: {}", dir_.string(), e.what());
  }
}

}  // namespace vbi::fem
