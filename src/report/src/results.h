#pragma once
// The results folder as the report reads it: summary.json (through JsonView), the
// histories read once, the study's cases and schemes, and notes about optional inputs
// that were missing. Every path taken from summary.json is confined to the folder.
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "json_view.h"
#include "vbi/report/csv.h"

namespace vbi::report {

/// The three responses the paper compares (Tables 4-6, Figs. 7-15), in its order.
struct Quantity {
  const char* key;           ///< reduction_vs_baseline_percent member
  const char* summary_key;   ///< probes.PROBE member, realisations member
  const char* column;        ///< histories column suffix
  const char* name;          ///< display name
  const char* unit;          ///< display unit
  double scale;              ///< SI -> display unit
  const char* history_axis;  ///< y-axis label of the history plot
};

/// Deflection (mm), acceleration (m/s^2), velocity (mm/s: the peaks are a few mm/s).
extern const Quantity kQuantities[3];

struct Case {
  std::string name;
  std::string label;
  JsonView json;
};

struct Scheme {
  std::string name;
  std::string label;
  std::vector<std::string> cases;
};

/// Everything read from DIR, plus notes about optional inputs that were missing.
struct Results {
  std::filesystem::path dir;  ///< the results folder, canonical
  std::string summary_file;
  nlohmann::ordered_json root_json;
  JsonView root;
  std::vector<Case> cases;
  std::vector<Scheme> schemes;
  std::string baseline;  ///< empty when not a study
  std::string probe;     ///< the probe the scheme comparisons use
  std::vector<std::string> notes;
  std::map<std::string, std::shared_ptr<CsvTable>> histories;
  std::map<std::string, std::string> thumbnails;  ///< data: URIs by still path, made once
  /// With a [sweep]: every case and scheme of summary.json, while `cases`, `schemes` and
  /// `baseline` keep only the sweep's reference point, so that every section but the
  /// sweep's shows one speed rather than each case at every speed. Empty without a sweep.
  std::vector<Case> sweep_cases;
  std::vector<Scheme> sweep_schemes;
  std::string sweep_point;  ///< the reference point's values as shown ("60 km/h")

  const Case* find_case(const std::string& name) const;
  /// find_case, then every sweep point.
  const Case* find_any_case(const std::string& name) const;
  bool is_study() const { return !baseline.empty() && find_case(baseline) != nullptr; }
  /// The baseline of a study, else the first case.
  const Case& reference_case() const;
  /// Index of a case in the study order: its colour in every chart (baseline 0, black).
  int colour_of(const std::string& case_name) const;

  /// Adds a note shown in the report's "Notes on the inputs" and logs it as a warning.
  void note(std::string text);

  /// A relative path from summary.json resolved inside DIR, with symbolic links
  /// followed: nullopt (and a note) when it is absolute, climbs out with "..", or
  /// resolves (through a link) to a file outside the results folder.
  std::optional<std::filesystem::path> inside(const std::string& rel, const std::string& what);

  /// histories/CASE.csv, read once; nullptr (and a note) when missing or unreadable.
  const CsvTable* history(const std::string& case_name);
};

/// Reads summary.json of `dir`; throws vbi::InputError naming the file and key path.
Results load_results(const std::filesystem::path& dir);

std::optional<double> probe_value(const Case& c, const std::string& probe, const char* key);
/// Reduction in percent, as the results contract defines it: 100 (1 - |case| / |baseline|).
std::optional<double> reduction(std::optional<double> value, std::optional<double> base);
/// The stored reduction when present (it is a contract field), else computed from the maxima.
std::optional<double> case_reduction(const Results& r, const Case& c, const Quantity& q);
/// Lower-case letters, digits and single dashes: for element ids.
std::string slug(std::string_view s);
std::string case_label(const Results& r, const std::string& name);

}  // namespace vbi::report
