#pragma once
// A case read from scene text held in the test, with rendering off: the tests that run
// the solver on a small scene (test_coupled, test_envelope) need no frames.
#include <string>

#include "vbi/scene/document.h"
#include "vbi/simulation/case_spec.h"
#include "vbi/simulation/scene_input.h"

namespace vbi::test {

inline simulation::CaseSpec parse_case(const std::string& text) {
  auto doc = scene::Document::parse(text, "test.toml");
  simulation::CaseSpec c = simulation::read_case(doc->root(), "test");
  c.render.enabled = false;
  return c;
}

}  // namespace vbi::test
