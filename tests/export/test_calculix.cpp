// The CalculiX export checked by a second FE program: each model is written with
// write_calculix_deck, solved by CalculiX (ccx, Debian calculix-ccx), and its natural
// frequencies compared with vbi's own modal analysis of the same model. CalculiX's beams
// are 3D bricks, not vbi's Euler-Bernoulli elements, so agreement tests both the export
// (nodes, orientations, sections, supports, springs, links, masses) and vbi's elements.
// Skips with a message when ccx is not installed (CI installs it: scripts/install-deps.sh).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "vbi/fem/assembly.h"
#include "vbi/fem/calculix.h"
#include "vbi/fem/modal.h"
#include "vbi/fem/section.h"
#include "vbi/simulation/scene_input.h"

namespace vbi::fem {
namespace {

namespace fs = std::filesystem;

bool have_ccx() { return std::system("command -v ccx > /dev/null 2>&1") == 0; }

fs::path work_dir(const std::string& name) {
  const fs::path d = fs::path(VBI_TEST_BINARY_DIR) / "calculix-export" / name;
  fs::create_directories(d);
  return d;
}

/// Exports `model`, runs ccx on it and returns its frequencies (Hz).
std::vector<double> ccx_frequencies(const Model& model, const std::string& name, int modes,
                                    CalculixDeck* deck_out = nullptr) {
  const fs::path dir = work_dir(name);
  {
    std::ofstream out(dir / (name + ".inp"));
    CalculixOptions o;
    o.modes = modes;
    o.heading = name;
    const CalculixDeck d = write_calculix_deck(out, model, o);
    if (deck_out) *deck_out = d;
  }
  fs::remove(dir / (name + ".dat"));
  const std::string cmd =
      fmt::format("cd '{}' && OMP_NUM_THREADS=1 ccx -i {} > ccx.log 2>&1", dir.string(), name);
  EXPECT_EQ(std::system(cmd.c_str()), 0) << "ccx failed, see " << (dir / "ccx.log").string();
  return read_calculix_frequencies(dir / (name + ".dat"));
}

std::vector<double> vbi_frequencies(const Model& model, int modes) {
  const AssembledModel sys = assemble(model);
  ModalRequest r;
  r.count = modes;
  const ModalResult res = modal_analysis(model, sys, r);
  return {res.frequency_hz.data(), res.frequency_hz.data() + res.frequency_hz.size()};
}

/// Records the comparison (gtest properties, in the XML/JSON output) and returns the
/// relative differences.
std::vector<double> compare(const std::string& name, const std::vector<double>& vbi,
                            const std::vector<double>& ccx, std::size_t n) {
  std::vector<double> rel;
  std::string key = name;
  std::replace(key.begin(), key.end(), ' ', '_');
  for (std::size_t i = 0; i < n && i < vbi.size() && i < ccx.size(); ++i) {
    rel.push_back((ccx[i] - vbi[i]) / vbi[i]);
    ::testing::Test::RecordProperty(fmt::format("{}_mode{}", key, i + 1),
                                    fmt::format("vbi {:.5f} Hz, CalculiX {:.5f} Hz, {:+.3f} %",
                                                vbi[i], ccx[i], 100.0 * rel.back()));
  }
  return rel;
}

Model scene_model(const std::string& path) {
  const auto study = simulation::load_study(path);
  return study.cases.front().bridge->model;
}

TEST(CalculixExport, ReadsTheEigenvalueTable) {
  const fs::path f = work_dir("parse") / "x.dat";
  std::ofstream(f) << "\n     E I G E N V A L U E   O U T P U T\n\n MODE NO    EIGENVALUE   "
                      "  FREQUENCY\n     REAL PART    IMAGINARY PART\n  (RAD/TIME) (CYCLES/TIME"
                      "  (RAD/TIME)\n\n      1   0.1960581E+03   0.1400208E+02   0.2228500E+01  "
                      " 0.0000000E+00\n      2   0.8449872E+04   0.9192318E+02   0.1463003E+02 "
                      "  0.0000000E+00\n\n P A R T I C I P A T I O N\n";
  const auto hz = read_calculix_frequencies(f);
  ASSERT_EQ(hz.size(), 2u);
  EXPECT_DOUBLE_EQ(hz[0], 2.2285);
  EXPECT_DOUBLE_EQ(hz[1], 14.63003);
  std::ofstream(f) << "no table\n";
  EXPECT_THROW(read_calculix_frequencies(f), Error);
}

// The verification beam (scenes/verification/simply-supported-modal.toml): vertical,
// lateral, torsional and axial modes of one straight member on pinned supports.
TEST(CalculixExport, SimplySupportedBeamFirstTenModesWithinHalfAPercent) {
  if (!have_ccx()) GTEST_SKIP() << "ccx (Debian package calculix-ccx) is not installed";
  const Model m = scene_model(std::string(VBI_TEST_SOURCE_DIR) +
                              "/scenes/verification/simply-supported-modal.toml");
  const auto f_vbi = vbi_frequencies(m, 12);
  const auto f_ccx = ccx_frequencies(m, "simple-beam", 12);
  const auto rel = compare("simply supported beam", f_vbi, f_ccx, 10);
  ASSERT_EQ(rel.size(), 10u);
  for (std::size_t i = 0; i < rel.size(); ++i)
    EXPECT_LT(std::abs(rel[i]), 0.005) << "mode " << i + 1;
}

// A two-storey space frame of steel tubes (columns) and box girders (floors), with a
// point mass, a rigid link and springs, so every kind of item the writer maps is used.
Model space_frame() {
  Model m;
  const Material steel = make_material("steel", 2.06e11, 0.3, 7850.0);
  m.sections.push_back(hollow_circle_section("column", steel, 0.4, 0.016));
  m.sections.push_back(box_section("girder", steel, 0.3, 0.5, 0.012, 0.02));
  const double X = 6.0, Y = 4.0, H = 4.0;
  const int per = 6;  // elements per member
  auto node = [&](const Eigen::Vector3d& x) {
    m.nodes.push_back({x});
    return static_cast<int>(m.nodes.size()) - 1;
  };
  auto member = [&](int a, int b, int sec, const Eigen::Vector3d& orient) {
    int prev = a;
    const Eigen::Vector3d xa = m.nodes[a].position, xb = m.nodes[b].position;
    for (int k = 1; k <= per; ++k) {
      const int next = k == per ? b : node(xa + (xb - xa) * (double(k) / per));
      Beam e;
      e.node_i = prev;
      e.node_j = next;
      e.section = sec;
      e.orientation = orient;
      m.beams.push_back(e);
      prev = next;
    }
  };
  const double cx[4] = {0, X, X, 0}, cy[4] = {0, 0, Y, Y};
  int level[3][4];
  for (int l = 0; l < 3; ++l)
    for (int c = 0; c < 4; ++c) level[l][c] = node({cx[c], cy[c], l * H});
  for (int c = 0; c < 4; ++c) {
    m.supports.push_back({level[0][c], kAllDofs});
    for (int l = 0; l < 2; ++l)
      member(level[l][c], level[l + 1][c], 0, Eigen::Vector3d(1.0, 0.3, 0.0));  // skew axes
  }
  for (int l = 1; l < 3; ++l)
    for (int c = 0; c < 4; ++c)
      member(level[l][c], level[l][(c + 1) % 4], 1, Eigen::Vector3d::UnitZ());
  // A machine on the top floor: a point mass on a node tied rigidly to a corner.
  const int machine = node({0.5, 0.5, 2 * H + 0.3});
  m.masses.push_back({machine, 800.0, Eigen::Vector3d(100.0, 120.0, 60.0)});
  m.rigid_links.push_back({level[2][0], machine, kAllDofs});
  // A bracing spring between two corners and a lateral spring to the ground.
  Spring s;
  s.node_i = level[1][1];
  s.node_j = level[2][2];
  s.stiffness = {2.0e6, 1.0e6, 0, 0, 0, 0};
  m.springs.push_back(s);
  Spring g;
  g.node_i = level[1][3];
  g.stiffness = {0, 5.0e6, 0, 0, 0, 0};
  m.springs.push_back(g);
  return m;
}

TEST(CalculixExport, SpaceFrameWithTubesAndBoxesWithinTwoPercent) {
  if (!have_ccx()) GTEST_SKIP() << "ccx (Debian package calculix-ccx) is not installed";
  const Model m = space_frame();
  const auto f_vbi = vbi_frequencies(m, 12);
  const auto f_ccx = ccx_frequencies(m, "space-frame", 12);
  const auto rel = compare("space frame", f_vbi, f_ccx, 10);
  ASSERT_EQ(rel.size(), 10u);
  for (std::size_t i = 0; i < rel.size(); ++i)
    EXPECT_LT(std::abs(rel[i]), 0.02) << "mode " << i + 1;
}

// One straight rib member (the study's four-tube CFST rib section, 20 elements of 5 m,
// clamped): bending and axial modes agree within 0.03 %; torsion modes drift apart with
// the mode number because the export lumps the polar inertia on the element ends
// (frequency low by about (k h)^2 / 24, k the wave number, h the element length) while
// vbi's consistent mass with a linear twist is high by about as much: -(k h)^2 / 12 in
// all, -3.3 % for the fourth torsion mode (-2.9 % measured).
TEST(CalculixExport, StraightRibMemberBendingWithinATenthOfAPercent) {
  if (!have_ccx()) GTEST_SKIP() << "ccx (Debian package calculix-ccx) is not installed";
  const Material steel = material_preset("Q345"), concrete = material_preset("C50");
  Model m;
  m.sections.push_back(with_added_mass(
      four_tube_cfst_section("rib", steel, concrete, 0.75, 0.012, 1.6, 2.6, 0.004), 300.0));
  for (int i = 0; i <= 20; ++i) m.nodes.push_back({Eigen::Vector3d(5.0 * i, 0.0, 0.0)});
  for (int i = 0; i < 20; ++i) {
    Beam b;
    b.node_i = i;
    b.node_j = i + 1;
    b.section = 0;
    m.beams.push_back(b);
  }
  m.supports.push_back({0, kAllDofs});
  m.supports.push_back({20, kAllDofs});
  const AssembledModel sys = assemble(m);
  ModalRequest r;
  r.count = 12;
  const ModalResult res = modal_analysis(m, sys, r);
  const std::vector<double> f_vbi(res.frequency_hz.data(),
                                  res.frequency_hz.data() + res.frequency_hz.size());
  const auto f_ccx = ccx_frequencies(m, "rib-member", 12);
  const auto rel = compare("straight rib member", f_vbi, f_ccx, 12);
  ASSERT_EQ(rel.size(), 12u);
  for (std::size_t i = 0; i < rel.size(); ++i) {
    if (res.dominant_direction[i] == "torsional")
      EXPECT_LT(std::abs(rel[i]), 0.035) << "torsional mode " << i + 1;
    else
      EXPECT_LT(std::abs(rel[i]), 0.001) << res.dominant_direction[i] << " mode " << i + 1;
  }
}

// The coarse arch (tests/simulation/data/arch-coarse.toml): every item of the model is
// representable (docs/calculix-export.md); the first three modes (rib lateral) agree
// within 0.5 %, and the first 20 within 5 %. The larger differences (up to 4.6 %, CalculiX
// higher, on modes 4, 6, 8, 12, 13 and 18) are not explained yet: they are not the stiff
// arms (a 100 times softer arm material leaves them unchanged), not the ties as penalty arms
// (< 0.001 % in vbi), not mass lumping (vbi's own lumped mass moves them -0.9..+0.8 %), and
// they shrink to 1.9 % when the polar inertia arms are left out (docs/calculix-export.md,
// "Open").
TEST(CalculixExport, CoarseArch) {
  if (!have_ccx()) GTEST_SKIP() << "ccx (Debian package calculix-ccx) is not installed";
  const Model m =
      scene_model(std::string(VBI_TEST_SOURCE_DIR) + "/tests/simulation/data/arch-coarse.toml");
  const auto f_vbi = vbi_frequencies(m, 20);
  CalculixDeck deck;
  const auto f_ccx = ccx_frequencies(m, "arch-coarse", 20, &deck);
  for (std::size_t i = 0; i < deck.notes.size(); ++i)
    RecordProperty(fmt::format("note{}", i + 1), deck.notes[i]);
  const auto rel = compare("coarse arch", f_vbi, f_ccx, 20);
  ASSERT_EQ(rel.size(), 20u);
  for (std::size_t i = 0; i < rel.size(); ++i)
    EXPECT_LT(std::abs(rel[i]), i < 3 ? 0.005 : 0.05) << "mode " << i + 1;
}

}  // namespace
}  // namespace vbi::fem
