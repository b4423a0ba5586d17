// Fuzzes scene loading as `vbi validate` and `vbi run` do it, up to (not including) the
// solver: any input must be read or rejected with a vbi::InputError; any other
// exception, a crash or a sanitizer report is a bug.
//
// One input is several files: the text up to the first line "#=== NAME" is
// /fuzz/scene.toml, each such line starts /fuzz/NAME. `extends` and a study's
// `scene = "NAME"` resolve against these (Document::load with an in-memory FileSource);
// vehicle presets come from the data root as usual. Reached: the pre-scan and toml++,
// every Table accessor, extends chains, studies, the simple-beam and cfst-arch readers,
// bridge generation and validation for small models, vehicles (assembled), roads, the
// work estimate, the FE assembly and the road profile.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "vbi/core/error.h"
#include "vbi/fem/assembly.h"
#include "vbi/road/profile.h"
#include "vbi/scene/document.h"
#include "vbi/simulation/bridge_input.h"
#include "vbi/simulation/scene_input.h"

namespace {

namespace fs = std::filesystem;
using vbi::scene::Table;

std::map<std::string, std::string> split_files(std::string_view text) {
  std::map<std::string, std::string> files;
  std::string name = "/fuzz/scene.toml";
  std::size_t pos = 0;
  for (;;) {
    std::size_t mark = text.find("\n#=== ", pos);
    std::string_view part =
        text.substr(pos, mark == std::string_view::npos ? text.npos : mark - pos + 1);
    files[name] += std::string(part);
    if (mark == std::string_view::npos) break;
    std::size_t eol = text.find('\n', mark + 6);
    std::string_view n = text.substr(mark + 6, eol == text.npos ? text.npos : eol - mark - 6);
    name = (fs::path("/fuzz") / std::string(n)).lexically_normal().string();
    if (eol == text.npos) break;
    pos = eol + 1;
  }
  return files;
}

// Reads every key of a table with every accessor, recursing into sub-tables.
void walk(const Table& t, int depth) {
  if (depth > 8) return;
  for (const auto& key : t.keys()) {
    auto attempt = [&](auto&& f) {
      try {
        f();
      } catch (const vbi::InputError&) {
      }
    };
    attempt([&] { t.number(key, vbi::scene::Range::positive("m"), 1.0); });
    attempt([&] { t.integer(key, -5, 5, 0); });
    attempt([&] { t.string(key, ""); });
    attempt([&] { t.boolean(key, false); });
    attempt([&] { t.numbers(key, vbi::scene::Range{}); });
    attempt([&] { t.strings(key); });
    attempt([&] { t.file_path(key); });
    attempt([&] {
      if (auto sub = t.optional_table(key)) walk(*sub, depth + 1);
    });
    attempt([&] {
      for (const auto& sub : t.tables(key)) walk(sub, depth + 1);
    });
  }
  try {
    t.finish();
  } catch (const vbi::InputError&) {
  }
}

// Whether the full case reading stays cheap: small simple beams only. The cfst-arch
// generator builds thousands of elements, so for it only the reader runs.
bool cheap_bridge(const Table& root) {
  auto b = root.optional_table("bridge");
  if (!b) return true;  // a study: its cases are checked one by one below
  if (b->string("type", "") != "simple-beam") return false;
  return b->integer("elements", 2, 200, 40) <= 200;
}

void cases_up_to_the_solver(const vbi::simulation::StudySpec& study) {
  for (const auto& c : study.cases) {
    if (c.bridge->model.nodes.size() <= 400) (void)vbi::fem::assemble(c.bridge->model);
    if (c.road.roughness && c.road.roughness->harmonics <= 2000) {
      vbi::road::HarmonicProfile profile(*c.road.roughness);
      for (double x : {0.0, 1.0, 10.0}) (void)profile.height(x, 0);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 20)) return 0;  // the size limit itself has a regression test
  const auto files = split_files(std::string_view(reinterpret_cast<const char*>(data), size));
  vbi::scene::FileSource source = [&](const fs::path& p,
                                      std::size_t max_bytes) -> std::optional<std::string> {
    auto it = files.find(p.lexically_normal().string());
    if (it == files.end()) return std::nullopt;
    return it->second.substr(0, max_bytes + 1);
  };
  try {
    auto doc = vbi::scene::Document::load("/fuzz/scene.toml", source);
    walk(doc->root(), 0);
    const Table root = vbi::scene::Document::load("/fuzz/scene.toml", source)->root();
    // The cfst-arch generator builds thousands of elements: for it only the reader runs
    // (wherever the type is named: a study's [cases.set] can switch to it too).
    const std::string_view all(reinterpret_cast<const char*>(data), size);
    if (all.find("cfst-arch") != std::string_view::npos) {
      if (auto b = root.optional_table("bridge")) (void)vbi::simulation::read_cfst_arch(*b);
      return 0;
    }
    // A study's cases name their own scenes: each must be cheap too.
    for (const auto& [name, text] : files) {
      if (name == "/fuzz/scene.toml") continue;
      auto d = vbi::scene::Document::load(name, source);
      if (!cheap_bridge(d->root())) return 0;
    }
    if (!cheap_bridge(root)) return 0;
    cases_up_to_the_solver(vbi::simulation::load_study("/fuzz/scene.toml", source));
  } catch (const vbi::InputError&) {
  } catch (const vbi::SolverError&) {
    // A valid-looking model that cannot be solved is an acceptable outcome.
  }
  return 0;
}
