#pragma once
// Limits checked on the raw text before it reaches toml++, which recurses once per
// dotted-key segment and nesting level and has no bound of its own on dotted keys
// (Debian's 3.3.0 overflows the stack on `a.a.a...` with 40000 segments).
#include <cstddef>
#include <string>
#include <string_view>

namespace vbi::scene {

/// Largest scene file, and largest sum of a scene and its `extends` bases (bytes).
inline constexpr std::size_t kMaxSceneBytes = std::size_t{16} << 20;
/// Deepest table nesting a key may reach: header segments + dotted segments + the inline
/// tables and arrays around it. Real scenes reach 6 (`[cases.set.bridge.deck]`).
inline constexpr int kMaxKeyDepth = 64;

/// Throws vbi::InputError at the first place in `text` nested deeper than kMaxKeyDepth.
/// Anything else malformed is left for toml++ to report: this only measures.
void prescan(std::string_view text, const std::string& file_name);

}  // namespace vbi::scene
