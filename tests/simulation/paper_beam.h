#pragma once
// The paper's simply supported test beam as a scene's [bridge] table, shared by the tests
// that need a small real bridge (test_coupled, test_weight_scaling, tests/cli/test_jobs):
// L = 30 m, E = 2.94e10 Pa, I = 8.65 m^4, m = 3.6e4 kg/m, as in
// scenes/verification/paper-two-axle.toml. Each test picks its element count.
#include <string>

namespace vbi::test {

/// Starts with a newline, so it can follow any line of a scene.
inline std::string paper_beam_bridge(int elements) {
  std::string toml =
      "\n[bridge]\n"
      "type = \"simple-beam\"\n"
      "length_m = 30.0\n"
      "E_Pa = 2.94e10\n"
      "I_m4 = 8.65\n"
      "mass_per_length_kg_m = 3.6e4\n"
      "elements = ";
  toml += std::to_string(elements);
  toml += '\n';
  return toml;
}

}  // namespace vbi::test
