#pragma once
// How the original bridge's peak responses scale with the weight of the truck crossing it,
// when a study holds the same bridge crossed by trucks of different weight
// (docs/results-format.md, `truck_weight_scaling`).
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "vbi/simulation/study.h"

namespace vbi::simulation::comparison {

/// Rows for the baseline and every case on the same bridge (same bridge type, node count and first
/// ten frequencies) with one vehicle of another weight, sorted by weight, with a sentence on how
/// far linear scaling explains the gap to the paper's baseline deflection. Empty when fewer than
/// two weights are present.
std::optional<nlohmann::json> truck_weight_scaling(const StudySpec& study,
                                                   const std::vector<CaseOutcome>& outcomes,
                                                   const std::string& probe = "main-span-centre");

}  // namespace vbi::simulation::comparison
