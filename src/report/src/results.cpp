#include "results.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>

#include "vbi/core/error.h"
#include "vbi/core/log.h"

namespace vbi::report {

namespace fs = std::filesystem;

const Quantity kQuantities[3] = {
    {"deflection", "deflection_min_m", ".w_m", "Deflection", "mm", 1000.0,
     "deflection w (mm, up +)"},
    {"acceleration", "acceleration_absmax_m_s2", ".a_m_s2", "Acceleration", "m/s\u00b2", 1.0,
     "acceleration a (m/s\u00b2)"},
    {"velocity", "velocity_absmax_m_s", ".v_m_s", "Velocity", "mm/s", 1000.0, "velocity v (mm/s)"},
};

namespace {
// Summaries written before "main_probe" was recorded name the study's probe this way.
constexpr const char* kMainProbe = "main-span-centre";
}  // namespace

const Case* Results::find_case(const std::string& name) const {
  for (const auto& c : cases)
    if (c.name == name) return &c;
  return nullptr;
}

const Case& Results::reference_case() const {
  return is_study() ? *find_case(baseline) : cases.front();
}

const Case* Results::find_any_case(const std::string& name) const {
  if (const Case* c = find_case(name)) return c;
  for (const auto& c : sweep_cases)
    if (c.name == name) return &c;
  return nullptr;
}

int Results::colour_of(const std::string& case_name) const {
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (cases[i].name == case_name) return static_cast<int>(i);
  // A sweep point not shown takes the colour of the shown point of its base case.
  if (const Case* c = find_any_case(case_name)) {
    const auto base = c->json["sweep"]["base_case"].string();
    for (std::size_t i = 0; base && i < cases.size(); ++i)
      if (cases[i].json["sweep"]["base_case"].string() == base) return static_cast<int>(i);
  }
  return 0;
}

void Results::note(std::string text) {
  log::warn("report: {}", text);
  notes.push_back(std::move(text));
}

std::optional<fs::path> Results::inside(const std::string& rel, const std::string& what) {
  fs::path p(rel);
  bool unsafe = p.is_absolute() || rel.empty() || p.has_root_name();
  for (const auto& part : p)
    if (part == "..") unsafe = true;
  if (unsafe) {
    note(fmt::format("{}: '{}' is not a path inside the results folder; ignored", what, rel));
    return std::nullopt;
  }
  // Follow symbolic links and check the target: a still linked to /etc/passwd must not be
  // embedded. weakly_canonical also resolves a missing file's existing parents, so a
  // missing file is still reported as missing by the caller, not as unsafe.
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(dir / p, ec);
  if (ec) {
    note(fmt::format("{}: '{}' cannot be resolved ({}); ignored", what, rel, ec.message()));
    return std::nullopt;
  }
  auto [d, q] = std::mismatch(dir.begin(), dir.end(), resolved.begin(), resolved.end());
  if (d != dir.end()) {
    note(fmt::format("{}: '{}' leads outside the results folder (to {}); ignored", what, rel,
                     resolved.string()));
    return std::nullopt;
  }
  return resolved;
}

const CsvTable* Results::history(const std::string& case_name) {
  auto it = histories.find(case_name);
  if (it != histories.end()) return it->second.get();
  std::shared_ptr<CsvTable> table;
  const std::string rel = "histories/" + case_name + ".csv";
  auto p = inside(rel, "history of case '" + case_name + "'");
  if (p && !fs::exists(*p)) {
    note(fmt::format("{} is missing: no time histories for case '{}'", rel, case_name));
  } else if (p) {
    try {
      table = std::make_shared<CsvTable>(read_csv(*p));
    } catch (const InputError& e) {
      note(fmt::format("cannot read {}: {}", rel, e.what()));
    }
  }
  histories[case_name] = table;
  return table.get();
}

std::optional<double> probe_value(const Case& c, const std::string& probe, const char* key) {
  return c.json["probes"][probe][key].number();
}

std::optional<double> reduction(std::optional<double> value, std::optional<double> base) {
  if (!value || !base || *base == 0) return std::nullopt;
  return 100.0 * (1.0 - std::abs(*value) / std::abs(*base));
}

std::optional<double> case_reduction(const Results& r, const Case& c, const Quantity& q) {
  auto stored = c.json["reduction_vs_baseline_percent"][r.probe][q.key].number();
  if (stored) return stored;
  const Case* base = r.find_case(r.baseline);
  if (!base || base == &c) return std::nullopt;
  return reduction(probe_value(c, r.probe, q.summary_key),
                   probe_value(*base, r.probe, q.summary_key));
}

std::string slug(std::string_view s) {
  std::string out;
  for (char ch : s) {
    unsigned char c = static_cast<unsigned char>(ch);
    if (std::isalnum(c))
      out += static_cast<char>(std::tolower(c));
    else if (!out.empty() && out.back() != '-')
      out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "x" : out;
}

std::string case_label(const Results& r, const std::string& name) {
  const Case* c = r.find_case(name);
  return c ? c->label : name;
}

namespace {

std::optional<std::size_t> sweep_point_of(const Case& c) {
  JsonView sw = c.json["sweep"];
  if (!sw.is_object()) return std::nullopt;
  auto point = sw["point"].number();
  if (!point || *point < 0) return std::nullopt;
  return static_cast<std::size_t>(*point);
}

// A sweep of 7 cases over 11 speeds would otherwise draw 77 history plots, envelopes and
// mode-shape sets: the per-case sections show the reference point (the baseline scene's own
// speed, recorded by the writer; the middle point for summaries without it), the sweep
// section every point.
void focus_on_the_reference_point(Results& r) {
  JsonView sweep = r.root["sweep"];
  if (!sweep.is_object()) return;
  const auto points = sweep["points"].number().value_or(1.0);
  const auto ref = static_cast<std::size_t>(
      sweep["reference_point"].number().value_or(std::floor(points / 2.0)));
  std::vector<Case> shown;
  std::string baseline = r.baseline;
  const Case* old_baseline = r.find_case(r.baseline);
  const std::string baseline_base =
      old_baseline ? old_baseline->json["sweep"]["base_case"].string().value_or("") : "";
  for (const auto& c : r.cases) {
    const auto p = sweep_point_of(c);
    if (p && *p != ref) continue;
    shown.push_back(c);
    if (p && !baseline_base.empty() &&
        c.json["sweep"]["base_case"].string().value_or("") == baseline_base)
      baseline = c.name;
  }
  if (shown.empty()) return;
  JsonView values = shown.front().json["sweep"]["values"];
  JsonView dims = sweep["dimensions"];
  for (std::size_t i = 0; i < dims.size(); ++i) {
    const std::string key = dims.at(i)["key"].text();
    const std::string v = values[key].text();
    r.sweep_point +=
        (r.sweep_point.empty() ? "" : ", ") + (key == "speed_km_h" ? v + " km/h" : key + " " + v);
  }
  r.sweep_cases = std::move(r.cases);
  r.sweep_schemes = r.schemes;
  r.cases = std::move(shown);
  r.baseline = baseline;
  for (auto& s : r.schemes)
    std::erase_if(s.cases, [&](const std::string& n) { return !r.find_case(n); });
  std::erase_if(r.schemes, [](const Scheme& s) { return s.cases.empty(); });
}

}  // namespace

Results load_results(const fs::path& dir) {
  Results r;
  const fs::path summary = dir / "summary.json";
  r.summary_file = summary.string();
  if (!fs::is_directory(dir))
    throw InputError(SourceLocation{dir.string()}, "",
                     "results folder not found (expected a folder written by `vbi run`)");
  r.dir = fs::canonical(dir);
  if (!fs::exists(summary))
    throw InputError(SourceLocation{r.summary_file}, "",
                     "summary.json is missing from the results folder, so there is nothing to "
                     "report (run `vbi run --out DIR` first)");
  std::ifstream in(summary, std::ios::binary);
  if (!in) throw InputError(SourceLocation{r.summary_file}, "", "cannot open the file");
  try {
    r.root_json = nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(SourceLocation{r.summary_file}, "",
                     fmt::format("not valid JSON (byte {}): {}", e.byte, e.what()));
  }
  r.root = JsonView(&r.root_json, "", r.summary_file);
  if (!r.root.is_object()) r.root.fail("a JSON object at the top level");
  JsonView cases = r.root["cases"];
  if (!cases.is_array() || cases.size() == 0)
    throw InputError(SourceLocation{r.summary_file}, "cases",
                     "expected a non-empty array of cases");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    JsonView c = cases.at(i);
    auto name = c["name"].string();
    if (!name) c["name"].fail("a string (the case name)");
    r.cases.push_back(Case{*name, c["label"].string().value_or(*name), c});
  }
  r.baseline = r.root["baseline"].string().value_or("");
  if (!r.baseline.empty() && !r.find_case(r.baseline))
    throw InputError(SourceLocation{r.summary_file}, "baseline",
                     fmt::format("names case '{}', which is not in cases", r.baseline));
  JsonView schemes = r.root["schemes"];
  for (std::size_t i = 0; i < schemes.size(); ++i) {
    JsonView s = schemes.at(i);
    Scheme scheme;
    scheme.name = s["name"].string().value_or(fmt::format("scheme-{}", i + 1));
    scheme.label = s["label"].string().value_or(scheme.name);
    for (const auto& c : s["cases"].strings()) {
      if (!r.find_case(c))
        throw InputError(SourceLocation{r.summary_file}, s["cases"].path(),
                         fmt::format("names case '{}', which is not in cases", c));
      scheme.cases.push_back(c);
    }
    r.schemes.push_back(std::move(scheme));
  }
  focus_on_the_reference_point(r);
  // A study without declared schemes is compared as one group of all its cases.
  if (r.is_study() && r.schemes.empty() && r.cases.size() > 1) {
    Scheme all{"all-cases", "All cases against the baseline", {}};
    for (const auto& c : r.cases)
      if (c.name != r.baseline) all.cases.push_back(c.name);
    r.schemes.push_back(std::move(all));
  }
  // The comparison probe: the one the writer names ("main_probe"); for older summaries the
  // study's main-span centre, else the first probe named.
  const Case& first = r.reference_case();
  auto probes = first.json["probes"].keys();
  if (auto main = r.root["main_probe"].string()) {
    r.probe = *main;
  } else {
    r.probe = std::find(probes.begin(), probes.end(), kMainProbe) != probes.end()
                  ? kMainProbe
                  : (probes.empty() ? kMainProbe : probes.front());
  }
  return r;
}

}  // namespace vbi::report
