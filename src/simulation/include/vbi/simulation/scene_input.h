#pragma once
// Turns a scene file (one case) or a study file (several cases) into checked specs.
#include <filesystem>

#include "vbi/scene/document.h"
#include "vbi/simulation/case_spec.h"

namespace vbi::simulation {

/// Reads and checks SCENE; throws vbi::InputError (file:line:col: key: what was expected).
StudySpec load_study(const std::filesystem::path& scene);
/// The same, reading the scene, its bases and its cases' scenes from `source` (vehicle
/// presets still come from the data root).
StudySpec load_study(const std::filesystem::path& scene, const scene::FileSource& source);

/// One case from a scene document (used by load_study and by tests).
CaseSpec read_case(const scene::Table& root, const std::string& name);

/// The built-in default study (the arch bridge reinforcement study).
std::filesystem::path default_study_path();

}  // namespace vbi::simulation
