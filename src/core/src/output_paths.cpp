#include "vbi/core/output_paths.h"

#include <fmt/format.h>

#include <system_error>

#include "vbi/core/error.h"

namespace vbi {

namespace fs = std::filesystem;

std::string path_component_problem(std::string_view name) {
  if (name.empty()) return "a name must not be empty";
  if (name.size() > kMaxNameLength)
    return fmt::format("a name has at most {} characters, this one has {}", kMaxNameLength,
                       name.size());
  if (name == "." || name == "..") return fmt::format("\"{}\" is not a usable name", name);
  if (name.front() == '-') return "a name must not start with '-'";
  if (name.front() == '.') return "a name must not start with '.'";
  for (char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '/' || ch == '\\')
      return fmt::format("a name becomes a file name and must not contain '{}'", ch);
    if (c < 0x20 || c == 0x7f)
      return fmt::format("a name must not contain control characters (found byte 0x{:02x})", c);
  }
  return "";
}

std::string csv_header_problem(std::string_view name) {
  if (name.empty()) return "a name must not be empty";
  for (char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == ',' || ch == '"')
      return fmt::format("a name becomes a CSV column header and must not contain '{}'", ch);
    if (c < 0x20 || c == 0x7f)
      return fmt::format(
          "a name must not contain line breaks or control characters (found "
          "byte 0x{:02x})",
          c);
  }
  return "";
}

fs::path path_inside(const fs::path& root, const fs::path& relative) {
  bool ok = !relative.empty() && relative.is_relative() && !relative.has_root_name();
  int depth = 0;
  for (const auto& part : relative.lexically_normal()) {
    if (part == "..")
      --depth;
    else if (part != "." && !part.empty())
      ++depth;
    if (depth < 0) ok = false;
  }
  if (!ok || depth == 0)
    throw Error(fmt::format("internal error: output path \"{}\" would leave the output folder {}",
                            relative.string(), root.string()));
  return root / relative;
}

void remove_outputs_in(const fs::path& root, const fs::path& relative,
                       const std::function<bool(const std::string&)>& made_by_vbi) {
  const fs::path dir = path_inside(root, relative);
  std::error_code ec;
  const auto st = fs::symlink_status(dir, ec);
  if (ec || st.type() == fs::file_type::not_found) return;
  if (st.type() != fs::file_type::directory)
    throw Error(fmt::format("{} is in the way of an output folder (not a folder)", dir.string()));
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto t = e.symlink_status().type();
    if (t == fs::file_type::directory) continue;
    if (made_by_vbi(e.path().filename().string())) fs::remove(e.path());
  }
  if (fs::is_empty(dir, ec) && !ec) fs::remove(dir, ec);
}

}  // namespace vbi
