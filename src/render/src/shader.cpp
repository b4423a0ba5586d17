#include "vbi/render/shader.h"

#include <fmt/format.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "vbi/core/data_paths.h"
#include "vbi/core/error.h"
#if VBI_WITH_OSMESA
#include "gl_context.h"
#else
#include "osmesa_engine.h"
#endif

namespace vbi::render {

ShaderSource load_shader(const std::string& file_name) {
  const auto relative = std::filesystem::path("shaders") / file_name;
  const auto path = data_file(relative);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("cannot read shader {}", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return {relative.generic_string(), text.str()};
}

std::vector<ShaderDiagnostic> parse_shader_log(const std::string& log) {
  // Mesa: "0:12(5): error: ...";  NVIDIA: "0(12) : error C0000: ...";
  // AMD/Intel: "ERROR: 0:12: ...".
  static const std::regex mesa(R"(^\s*\d+:(\d+)\((\d+)\):\s*(.*)$)");
  static const std::regex nvidia(R"(^\s*\d+\((\d+)\)\s*:\s*(.*)$)");
  static const std::regex other(R"(^\s*(ERROR|WARNING):\s*\d+:(\d+):\s*(.*)$)");
  std::vector<ShaderDiagnostic> out;
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::smatch m;
    if (std::regex_match(line, m, mesa)) {
      out.push_back({std::stoi(m[1]), std::stoi(m[2]), m[3]});
    } else if (std::regex_match(line, m, nvidia)) {
      out.push_back({std::stoi(m[1]), 0, m[2]});
    } else if (std::regex_match(line, m, other)) {
      std::string kind = m[1] == "ERROR" ? "error: " : "warning: ";
      out.push_back({std::stoi(m[2]), 0, kind + m[3].str()});
    } else {
      out.push_back({0, 0, line});
    }
  }
  return out;
}

std::string format_shader_log(const std::string& file_name, const std::string& log) {
  std::string out;
  for (const auto& d : parse_shader_log(log)) {
    if (!out.empty()) out += '\n';
    if (d.line > 0 && d.column > 0)
      out += fmt::format("{}:{}:{}: {}", file_name, d.line, d.column, d.message);
    else if (d.line > 0)
      out += fmt::format("{}:{}: {}", file_name, d.line, d.message);
    else
      out += fmt::format("{}: {}", file_name, d.message);
  }
  return out;
}

void check_shader_compiles(const ShaderSource& source, ShaderStage stage) {
#if VBI_WITH_OSMESA
  GlContext context(16, 16);
  GLuint shader = compile_shader(context.gl(), source, stage);
  context.gl().glDeleteShader(shader);
#else
  (void)source;
  (void)stage;
  require_osmesa();  // throws: built without OSMesa
#endif
}

}  // namespace vbi::render
