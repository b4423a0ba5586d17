#pragma once
// The widest x86 vector instruction set the hand-written kernels (coupling's modal step,
// the deck envelope) may use: what the CPU offers, capped by the environment variable
// VBI_SIMD ("baseline", "avx2" or "avx512"). Why a cap: the wider kernels round in a
// different order, so a user comparing two machines bit for bit pins both to one level,
// and the tests run every kernel variant on a machine that has them all.
namespace vbi::core {

enum class SimdLevel { baseline = 0, avx2 = 1, avx512 = 2 };

/// Decided once per process (CPU features, then VBI_SIMD); an unknown VBI_SIMD value
/// is ignored with a warning.
SimdLevel simd_level();

/// "baseline", "avx2 + fma" or "avx-512f", for logs.
const char* simd_level_name(SimdLevel level);

}  // namespace vbi::core
