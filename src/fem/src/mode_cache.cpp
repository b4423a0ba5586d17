#include "vbi/fem/mode_cache.h"

#include <fmt/format.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include "vbi/core/atomic_file.h"
#include "vbi/core/log.h"
#include "vbi/linsolve/compressed.h"

namespace vbi::fem {
namespace {

// Bump when the entry layout or the meaning of the stored pairs changes.
constexpr std::uint32_t kFormatVersion = 1;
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

std::uint64_t checksum(const std::vector<char>& data, std::size_t size) {
  Hash128 h;
  h.bytes(data.data(), size);
  return h.digest()[0];
}

struct Header {
  std::array<char, 8> magic;
  std::uint32_t version;
  std::uint32_t reserved;
  char key[32];
  std::int64_t rows;
  std::int64_t modes;
};
static_assert(sizeof(Header) == 64);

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

std::string ModeCache::key(const Eigen::SparseMatrix<double>& K,
                           const Eigen::SparseMatrix<double>& M, const std::string& request) {
  Hash128 h;
  h.value(kFormatVersion);
  hash_sparse(h, K);
  hash_sparse(h, M);
  h.value(static_cast<std::uint64_t>(request.size()));
  h.bytes(request.data(), request.size());
  const auto d = h.digest();
  return fmt::format("{:016x}{:016x}", d[0], d[1]);
}

std::filesystem::path ModeCache::path_of(const std::string& key) const {
  return dir_ / (key + ".modes");
}

std::optional<CachedPairs> ModeCache::load(const std::string& key) const {
  const std::filesystem::path path = path_of(key);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  auto bad = [&](const char* why) -> std::optional<CachedPairs> {
    log::warn("mode cache entry {} is unusable ({}); the modes are computed again", path.string(),
              why);
    return std::nullopt;
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) return bad("cannot be read");
  std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < sizeof(Header) + sizeof(std::uint64_t)) return bad("truncated");
  Header h;
  std::memcpy(&h, data.data(), sizeof h);
  if (h.magic != kMagic || h.version != kFormatVersion) return bad("unknown format");
  if (std::string(h.key, 32) != key) return bad("holds another key");
  if (h.rows < 0 || h.modes < 0 || h.rows > (std::int64_t{1} << 31) ||
      h.modes > (std::int64_t{1} << 31))
    return bad("bad dimensions");
  const auto rows = static_cast<std::size_t>(h.rows), modes = static_cast<std::size_t>(h.modes);
  const std::size_t payload = sizeof(Header) + sizeof(double) * modes * (rows + 1);
  if (data.size() != payload + sizeof(std::uint64_t)) return bad("truncated or oversized");
  std::uint64_t stored = 0;
  std::memcpy(&stored, data.data() + payload, sizeof stored);
  if (stored != checksum(data, payload)) return bad("checksum mismatch");
  CachedPairs p;
  p.values.resize(h.modes);
  p.vectors.resize(h.rows, h.modes);
  std::memcpy(p.values.data(), data.data() + sizeof(Header), sizeof(double) * modes);
  std::memcpy(p.vectors.data(), data.data() + sizeof(Header) + sizeof(double) * modes,
              sizeof(double) * modes * rows);
  return p;
}

void ModeCache::store(const std::string& key, const CachedPairs& pairs) const {
  try {
    std::filesystem::create_directories(dir_);
    Header h{};
    h.magic = kMagic;
    h.version = kFormatVersion;
    std::memcpy(h.key, key.data(), std::min<std::size_t>(key.size(), 32));
    h.rows = pairs.vectors.rows();
    h.modes = pairs.values.size();
    const auto modes = static_cast<std::size_t>(h.modes), rows = static_cast<std::size_t>(h.rows);
    std::vector<char> data(sizeof(Header) + sizeof(double) * modes * (rows + 1));
    std::memcpy(data.data(), &h, sizeof h);
    std::memcpy(data.data() + sizeof(Header), pairs.values.data(), sizeof(double) * modes);
    std::memcpy(data.data() + sizeof(Header) + sizeof(double) * modes, pairs.vectors.data(),
                sizeof(double) * modes * rows);
    const std::uint64_t sum = checksum(data, data.size());
    AtomicFile file(path_of(key), true);
    file.stream().write(data.data(), static_cast<std::streamsize>(data.size()));
    file.stream().write(reinterpret_cast<const char*>(&sum), sizeof sum);
    file.commit();
  } catch (const std::exception& e) {
    log::warn("could not store modes in the cache {}: {}", dir_.string(), e.what());
  }
}

}  // namespace vbi::fem
