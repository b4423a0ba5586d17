#include "vbi/core/simd.h"

#include <cstdlib>
#include <string_view>

#include "vbi/core/log.h"

namespace vbi::core {

namespace {

SimdLevel detect() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  if (!(__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")))
    return SimdLevel::baseline;
  return __builtin_cpu_supports("avx512f") ? SimdLevel::avx512 : SimdLevel::avx2;
#else
  return SimdLevel::baseline;
#endif
}

SimdLevel decide() {
  SimdLevel level = detect();
  const char* cap = std::getenv("VBI_SIMD");
  if (cap == nullptr || *cap == '\0') return level;
  const std::string_view c(cap);
  SimdLevel limit = level;
  if (c == "baseline")
    limit = SimdLevel::baseline;
  else if (c == "avx2")
    limit = SimdLevel::avx2;
  else if (c == "avx512")
    limit = SimdLevel::avx512;
  else
    log::warn("VBI_SIMD={} is not one of baseline, avx2, avx512; ignored", c);
  return static_cast<int>(limit) < static_cast<int>(level) ? limit : level;
}

}  // namespace

SimdLevel simd_level() {
  // A function-local static: thread-safe initialisation, decided once.
  static const SimdLevel level = decide();
  return level;
}

const char* simd_level_name(SimdLevel level) {
  switch (level) {
    case SimdLevel::avx512:
      return "avx-512f";
    case SimdLevel::avx2:
      return "avx2 + fma";
    case SimdLevel::baseline:
      break;
  }
  return "baseline";
}

}  // namespace vbi::core
