#pragma once
// Names from a scene become file and folder names under the output folder, and some
// become CSV column headers. These checks say why a name cannot serve (the scene
// reader turns that into a located InputError), and the path helpers are the last
// line of defence: whatever is written or deleted stays inside the output root.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace vbi {

/// Longest name accepted as one path component (bytes); file systems stop at 255.
inline constexpr std::size_t kMaxNameLength = 200;

/// Why `name` cannot be one component of an output path, or "" when it can.
/// Rejected: empty, longer than kMaxNameLength, ".", "..", a leading '-' (read as an
/// option by ffmpeg and shells) or '.' (hidden, and the prefix of vbi's temporary
/// files), '/', '\\', NUL and every other control character.
std::string path_component_problem(std::string_view name);

/// Why `name` cannot be a CSV column header (RFC 4180 without quoting), or "" when it
/// can: empty, ',', '"', a line break or another control character.
std::string csv_header_problem(std::string_view name);

/// `root / relative`, after checking that `relative` is relative and, taken lexically,
/// never leaves `root` (no ".." climbing out). Throws vbi::Error otherwise: names are
/// checked when the scene is read, so reaching this is a bug, never bad input.
std::filesystem::path path_inside(const std::filesystem::path& root,
                                  const std::filesystem::path& relative);

/// Removes the files in root/relative (a folder vbi fills) whose file name satisfies
/// `made_by_vbi`, then the folder itself if that left it empty. Nothing outside root is
/// touched: a symbolic link is removed as a link, never followed, and sub-folders are
/// left alone. A missing folder is not an error.
void remove_outputs_in(const std::filesystem::path& root, const std::filesystem::path& relative,
                       const std::function<bool(const std::string&)>& made_by_vbi);

}  // namespace vbi
