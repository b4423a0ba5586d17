#pragma once
// A [sweep] table turns each case of a scene or study into one case per point of the
// cartesian product of its lists (speeds, seeds, realisation counts, vehicle presets,
// lanes, directions, roughness classes). The generated cases are ordinary study cases,
// named BASE@VALUE@VALUE... ("original@80kmh"), so every later stage (tasks, outputs,
// shards, MPI) treats them like any other case. See docs/sweeps-and-clusters.md.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vbi/scene/document.h"
#include "vbi/simulation/case_spec.h"

namespace vbi::simulation {

/// One swept key with its values as read, and where each value was written.
struct SweepDimension {
  std::string key;                  ///< "speed_km_h", "seed", "vehicle", ...
  std::vector<std::string> values;  ///< as shown in names and summary.json ("80", "B")
  std::vector<double> numbers;      ///< the numeric values (speeds, seeds, counts); else empty
  SourceLocation where;             ///< of the key's value in the scene
  std::string key_path;             ///< "sweep.speed_km_h"
};

struct SweepSpec {
  std::vector<SweepDimension> dimensions;  ///< in naming order; empty: no sweep
  /// Number of points of the cartesian product (1 without dimensions).
  std::size_t points() const;
};

/// Reads root's [sweep] table (every key checked, file:line:col errors); an absent
/// table gives an empty spec.
SweepSpec read_sweep(const scene::Table& root);

/// The cases of `base` at every sweep point, in product order (the first dimension
/// varies slowest). Each value is checked against the case (a lane the bridge has, a
/// random road for seeds and classes, ...) and a refusal points at the sweep key.
std::vector<CaseSpec> expand_sweep(const CaseSpec& base, const SweepSpec& sweep);

/// Applies a sweep to a study: replaces its cases by the generated ones, maps the
/// baseline, schemes and side-by-side case onto them, and records the dimensions.
void apply_sweep(StudySpec& study, const SweepSpec& sweep);

/// summary.json's "sweep" object from the written case entries (docs/results-format.md):
/// the dimensions, and per base case and probe the DAF and peak acceleration against
/// speed (mean and standard deviation over every realisation at that speed, the worst
/// speed). Null when the study has no sweep.
nlohmann::json sweep_summary(const StudySpec& study, const nlohmann::json& cases);

}  // namespace vbi::simulation
