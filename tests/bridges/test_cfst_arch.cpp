// The CFST arch generator: geometry against the arch-axis equation, member counts,
// connectivity and static solvability, mass against a hand sum of the parts, the
// paper's Table 3 variants changing only what they should, and plausibility of the
// frequencies and of the static deflection under a truck-sized load.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <set>

#include "vbi/bridges/cfst_arch.h"
#include "vbi/core/error.h"
#include "vbi/fem/assembly.h"
#include "vbi/fem/deck.h"
#include "vbi/fem/modal.h"
#include "vbi/fem/section.h"

namespace vbi::bridges {
namespace {

constexpr double kPi = std::numbers::pi;
namespace g = cfst_groups;

// Catenary arch axis written out independently of the generator:
// z = z_s + f - f / (m - 1) (cosh(k xi) - 1), k = arccosh(m), xi = 2 s / L - 1.
double catenary_z(double L, double f, double m, double zs, double s) {
  const double xi = 2.0 * s / L - 1.0;
  return zs + f - f / (m - 1.0) * (std::cosh(std::acosh(m) * xi) - 1.0);
}
double parabola_z(double L, double f, double zs, double s) {
  return zs + 4.0 * f * s * (L - s) / (L * L);
}

std::vector<double> span_starts(const CfstArchParameters& p) {
  std::vector<double> x{0.0};
  for (double L : p.spans_m) x.push_back(x.back() + L);
  return x;
}
int span_of(const CfstArchParameters& p, double x) {
  const auto s = span_starts(p);
  for (int i = 0; i + 1 < static_cast<int>(s.size()); ++i)
    if (x >= s[i] - 1e-9 && x <= s[i + 1] + 1e-9) return i;
  return -1;
}
int panels(const CfstArchParameters& p, int i) {
  return 2 *
         std::max(2, static_cast<int>(std::lround(0.5 * p.spans_m[i] / p.cross_beams.spacing_m)));
}

double length(const fem::Model& m, int i, int j) {
  return (m.nodes[j].position - m.nodes[i].position).norm();
}

class CfstArch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    original_ = std::make_unique<GeneratedBridge>(generate_cfst_arch(CfstArchParameters{}));
  }
  static void TearDownTestSuite() { original_.reset(); }
  static std::unique_ptr<GeneratedBridge> original_;
};
std::unique_ptr<GeneratedBridge> CfstArch::original_;

TEST_F(CfstArch, SpansAndRisesOfTheRibs) {
  const CfstArchParameters p;
  const fem::Model& m = original_->model;
  const auto xs = span_starts(p);
  EXPECT_DOUBLE_EQ(xs.back(), 402.0);
  EXPECT_DOUBLE_EQ(original_->deck.x_start, 0.0);
  EXPECT_DOUBLE_EQ(original_->deck.x_end, 402.0);
  for (int i = 0; i < 3; ++i) {
    double zmax = -1e9, xmin = 1e9, xmax = -1e9, zmin = 1e9;
    for (const auto& b : m.beams) {
      if (b.group != g::kRib) continue;
      for (int n : {b.node_i, b.node_j}) {
        const auto& x = m.nodes[n].position;
        if (span_of(p, 0.5 * (m.nodes[b.node_i].position.x() + m.nodes[b.node_j].position.x())) !=
            i)
          continue;
        zmax = std::max(zmax, x.z());
        zmin = std::min(zmin, x.z());
        xmin = std::min(xmin, x.x());
        xmax = std::max(xmax, x.x());
      }
    }
    EXPECT_NEAR(xmax - xmin, p.spans_m[i], 1e-9) << "span " << i;
    EXPECT_NEAR(zmin, -p.springing_below_deck_m, 1e-9);
    // Even panel counts put a rib node at the crown.
    EXPECT_NEAR(zmax - zmin, p.rise_to_span[i] * p.spans_m[i], 1e-9) << "rise of span " << i;
  }
}

TEST_F(CfstArch, RibNodesLieOnTheCatenaryAxis) {
  const CfstArchParameters p;
  const fem::Model& m = original_->model;
  const auto xs = span_starts(p);
  int checked = 0;
  for (int n : m.node_sets.at("rib")) {
    const auto& x = m.nodes[n].position;
    const int i = span_of(p, x.x());
    ASSERT_GE(i, 0);
    const double s = x.x() - xs[i];
    const double z = catenary_z(p.spans_m[i], p.rise_to_span[i] * p.spans_m[i],
                                p.arch_axis_coefficient, -p.springing_below_deck_m, s);
    EXPECT_NEAR(x.z(), z, 1e-9) << "node " << n;
    EXPECT_NEAR(std::abs(x.y()), 0.5 * p.rib_spacing_m, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 200);
  // The library function agrees with the written-out catenary and tends to the parabola.
  CfstArchParameters q;
  q.axis = ArchAxis::kParabola;
  for (double s : {0.0, 10.0, 37.0, 74.0, 120.0, 148.0}) {
    EXPECT_NEAR(cfst_arch_axis_z(p, 1, s), catenary_z(148.0, 29.6, 1.347, -9.0, s), 1e-9);
    EXPECT_NEAR(cfst_arch_axis_z(q, 1, s), parabola_z(148.0, 29.6, -9.0, s), 1e-9);
  }
  q.axis = ArchAxis::kCatenary;
  q.arch_axis_coefficient = 1.0 + 1e-7;
  EXPECT_NEAR(cfst_arch_axis_z(q, 1, 37.0), parabola_z(148.0, 29.6, -9.0, 37.0), 1e-4);
}

TEST_F(CfstArch, SuspendersAtEveryCrossBeamWhereTheRibIsAbove) {
  const CfstArchParameters p;
  const fem::Model& m = original_->model;
  const auto xs = span_starts(p);
  int expected = 0;
  for (int i = 0; i < 3; ++i) {
    const int n = panels(p, i);
    for (int j = 1; j < n; ++j) {
      const double s = p.spans_m[i] * j / n;
      if (catenary_z(p.spans_m[i], p.rise_to_span[i] * p.spans_m[i], p.arch_axis_coefficient,
                     -p.springing_below_deck_m, s) >= p.suspenders.min_length_m)
        expected += 2;
    }
  }
  ASSERT_EQ(static_cast<int>(m.trusses.size()), expected);
  std::map<std::pair<int, int>, std::vector<double>> at;  // (span, side) -> x
  for (const auto& t : m.trusses) {
    EXPECT_EQ(t.group, g::kSuspender);
    const auto& a = m.nodes[t.node_i].position;
    const auto& b = m.nodes[t.node_j].position;
    EXPECT_NEAR(a.x(), b.x(), 1e-12);  // vertical
    EXPECT_NEAR(a.y(), b.y(), 1e-12);
    EXPECT_NEAR(a.z(), 0.0, 1e-12);  // lower end on the deck
    at[{span_of(p, a.x()), a.y() > 0}].push_back(a.x());
  }
  for (auto& [key, x] : at) {
    std::sort(x.begin(), x.end());
    const double spacing = p.spans_m[key.first] / panels(p, key.first);
    for (std::size_t k = 1; k < x.size(); ++k) EXPECT_NEAR(x[k] - x[k - 1], spacing, 1e-9);
    // Symmetric about the crown.
    EXPECT_NEAR(x.front() - xs[key.first], xs[key.first + 1] - x.back(), 1e-9);
  }
  // 148 m / 30 panels and 127 m / 26 panels: spacing near the nominal 5 m.
  EXPECT_NEAR(148.0 / panels(p, 1), 4.933, 1e-3);
  EXPECT_NEAR(127.0 / panels(p, 0), 4.885, 1e-3);
  RecordProperty("suspenders", static_cast<int>(m.trusses.size()));
}

TEST_F(CfstArch, EveryNodeIsConnectedAndSelfWeightSolves) {
  const fem::Model& m = original_->model;
  for (const auto& f : original_->figures) {
    std::string key = f.name;
    for (char& c : key)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    RecordProperty(key, fmt::format("{:g} {}", f.value, f.unit));
  }
  std::vector<int> uses(m.nodes.size(), 0);
  for (const auto& b : m.beams) ++uses[b.node_i], ++uses[b.node_j];
  for (const auto& t : m.trusses) ++uses[t.node_i], ++uses[t.node_j];
  for (const auto& s : m.springs) {
    ++uses[s.node_i];
    if (s.node_j >= 0) ++uses[s.node_j];
  }
  for (const auto& s : m.supports) ++uses[s.node];
  for (const auto& r : m.rigid_links) ++uses[r.master], ++uses[r.slave];
  for (std::size_t n = 0; n < uses.size(); ++n) EXPECT_GT(uses[n], 0) << "free node " << n;
  fem::validate(m);
  fem::validate_deck(m, original_->deck);

  const fem::AssembledModel sys = fem::assemble(m);
  // Self-weight: half of each member's weight at each end node (statically equivalent).
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m.dof_count());
  double weight = 0.0;
  auto add = [&](int i, int j, int sec) {
    const double w = 9.81 * m.sections[sec].mass_per_length * length(m, i, j);
    f[6 * i + 2] -= 0.5 * w;
    f[6 * j + 2] -= 0.5 * w;
    weight += w;
  };
  for (const auto& b : m.beams) add(b.node_i, b.node_j, b.section);
  for (const auto& t : m.trusses) add(t.node_i, t.node_j, t.section);
  const Eigen::VectorXd u = fem::solve_static(m, sys, f);
  ASSERT_TRUE(u.allFinite());
  const auto w = fem::deck_point_weights(m, original_->deck, 201.0, 0.0);
  const double wc = fem::apply(w.vertical, u);
  double umax = 0.0;
  for (int n = 0; n < static_cast<int>(m.nodes.size()); ++n)
    umax = std::max(umax, std::abs(u[6 * n + 2]));
  RecordProperty("self_weight_kN", fmt::format("{:.0f}", weight / 1e3));
  RecordProperty("self_weight_w_centre_mm", fmt::format("{:.1f}", wc * 1e3));
  RecordProperty("self_weight_w_largest_mm", fmt::format("{:.1f}", umax * 1e3));
  // A hingeless arch of this size deflects some cm under its own weight; a mechanism
  // or a missing connection would give metres or more.
  EXPECT_LT(wc, 0.0);
  EXPECT_LT(umax, 0.5);
  RecordProperty("free_dofs", sys.reduced_size());
}

TEST_F(CfstArch, TotalMassIsTheSumOfTheParts) {
  const CfstArchParameters p;
  const fem::Model& m = original_->model;
  const double rho_c = 2500.0, rho_s = 7850.0;  // GB 50009 reinforced concrete, GB 50017 steel
  const double L = 402.0, B = p.rib_spacing_m;
  const double deck = L * (rho_c * p.deck.thickness_m * B +
                           p.deck.pavement_density_kg_m3 * p.deck.pavement_thickness_m * B +
                           2.0 * p.deck.edge_mass_kg_m);
  int stations = 1;
  for (int i = 0; i < 3; ++i) stations += panels(p, i);
  const double cross = stations * rho_c * p.cross_beams.width_m * p.cross_beams.height_m * B;
  // Rib: four CFST chords plus lacing, along the arc length of the catenary (Simpson).
  const double D = p.ribs.tube_diameter_m, tw = p.ribs.tube_wall_m, di = D - 2.0 * tw;
  const double rib_kg_m =
      4.0 * (rho_s * kPi * (D * D - di * di) / 4.0 + rho_c * kPi * di * di / 4.0) +
      p.ribs.lacing_mass_kg_m;
  double arc = 0.0;
  double suspender_length = 0.0, column_length = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double Ls = p.spans_m[i], f = p.rise_to_span[i] * Ls;
    auto z = [&](double s) {
      return catenary_z(Ls, f, p.arch_axis_coefficient, -p.springing_below_deck_m, s);
    };
    const int N = 4000;
    const double h = Ls / N;
    auto ds = [&](double s) {
      const double dz = (z(std::min(Ls, s + 1e-6)) - z(std::max(0.0, s - 1e-6))) /
                        (std::min(Ls, s + 1e-6) - std::max(0.0, s - 1e-6));
      return std::sqrt(1.0 + dz * dz);
    };
    double sum = ds(0.0) + ds(Ls);
    for (int k = 1; k < N; ++k) sum += (k % 2 ? 4.0 : 2.0) * ds(k * h);
    arc += sum * h / 3.0;
    const int n = panels(p, i);
    for (int j = 1; j < n; ++j) {
      const double zj = z(Ls * j / n);
      if (zj >= p.suspenders.min_length_m) suspender_length += zj;
      if (zj <= -p.suspenders.min_length_m) column_length += -zj;
    }
  }
  const double ribs = 2.0 * arc * rib_kg_m;
  const double suspenders = 2.0 * suspender_length * rho_s * kPi * p.suspenders.diameter_m *
                            p.suspenders.diameter_m / 4.0;
  const double columns = 2.0 * column_length * rho_c * p.columns.width_m * p.columns.depth_m;
  const double piers = 2.0 * 2.0 *
                       (p.piers.height_m + p.springing_below_deck_m - p.piers.bearing_gap_m) *
                       rho_c * p.piers.width_m * p.piers.depth_m;
  const double caps = 2.0 * B * rho_c * p.piers.cap_width_m * p.piers.cap_height_m;
  const double bd = p.bracing.tube_diameter_m, bi = bd - 2.0 * p.bracing.tube_wall_m;
  double brace_length = 0.0;
  for (const auto& b : m.beams)
    if (b.group == g::kBracing) brace_length += length(m, b.node_i, b.node_j);
  const double bracing = brace_length * rho_s * kPi * (bd * bd - bi * bi) / 4.0;
  const double hand = deck + cross + ribs + suspenders + columns + piers + caps + bracing;
  const double model = fem::total_mass(m);
  RecordProperty("mass_t",
                 fmt::format("deck {:.0f}, cross beams {:.0f}, ribs {:.0f}, suspenders "
                             "{:.1f}, columns {:.0f}, piers {:.0f}, caps {:.0f}, bracing "
                             "{:.0f}; hand {:.0f}, model {:.0f}",
                             deck / 1e3, cross / 1e3, ribs / 1e3, suspenders / 1e3, columns / 1e3,
                             piers / 1e3, caps / 1e3, bracing / 1e3, hand / 1e3, model / 1e3));
  EXPECT_NEAR(model / hand, 1.0, 1e-3);
}

struct Diff {
  std::set<std::string> changed_groups;
  int added_beams = 0;
  bool same_nodes = true;
};
Diff compare(const fem::Model& a, const fem::Model& b) {
  Diff d;
  d.same_nodes = a.nodes.size() == b.nodes.size();
  for (std::size_t n = 0; d.same_nodes && n < a.nodes.size(); ++n)
    d.same_nodes = (a.nodes[n].position - b.nodes[n].position).norm() == 0.0;
  auto same = [](const fem::Section& x, const fem::Section& y) {
    return x.EA == y.EA && x.EIy == y.EIy && x.EIz == y.EIz && x.GJ == y.GJ &&
           x.mass_per_length == y.mass_per_length &&
           x.polar_inertia_per_length == y.polar_inertia_per_length;
  };
  std::size_t k = 0;
  for (std::size_t i = 0; i < b.beams.size(); ++i) {
    if (k < a.beams.size() && a.beams[k].node_i == b.beams[i].node_i &&
        a.beams[k].node_j == b.beams[i].node_j && a.beams[k].group == b.beams[i].group) {
      if (!same(a.sections[a.beams[k].section], b.sections[b.beams[i].section]))
        d.changed_groups.insert(b.beams[i].group);
      ++k;
    } else {
      ++d.added_beams;
      d.changed_groups.insert("+" + b.beams[i].group);
    }
  }
  EXPECT_EQ(k, a.beams.size()) << "beams of the original missing in the variant";
  EXPECT_EQ(a.trusses.size(), b.trusses.size());
  for (std::size_t i = 0; i < std::min(a.trusses.size(), b.trusses.size()); ++i)
    if (!same(a.sections[a.trusses[i].section], b.sections[b.trusses[i].section]))
      d.changed_groups.insert(b.trusses[i].group);
  return d;
}

TEST_F(CfstArch, DeckThicknessChangesOnlyTheSlab) {
  for (double t : {0.30, 0.35}) {
    CfstArchParameters p;
    p.deck.thickness_m = t;
    const GeneratedBridge v = generate_cfst_arch(p);
    const Diff d = compare(original_->model, v.model);
    EXPECT_TRUE(d.same_nodes);
    EXPECT_EQ(d.added_beams, 0);
    EXPECT_EQ(d.changed_groups,
              (std::set<std::string>{g::kSlab, g::kSlabJoint, g::kSlabTransverse}));
    const double dm = fem::total_mass(v.model) - fem::total_mass(original_->model);
    EXPECT_NEAR(dm, 2500.0 * (t - 0.25) * 18.0 * 402.0, 1e-6 * dm);
    // Bending stiffness of a strip goes with t^3.
    for (std::size_t i = 0; i < v.model.beams.size(); ++i)
      if (v.model.beams[i].group == g::kSlab) {
        const double r = v.model.sections[v.model.beams[i].section].EIy /
                         original_->model.sections[original_->model.beams[i].section].EIy;
        EXPECT_NEAR(r, std::pow(t / 0.25, 3), 1e-12);
        break;
      }
  }
}

TEST_F(CfstArch, SuspenderDiameterChangesOnlyTheSuspenders) {
  for (double dia : {0.15, 0.20}) {
    CfstArchParameters p;
    p.suspenders.diameter_m = dia;
    const GeneratedBridge v = generate_cfst_arch(p);
    const Diff d = compare(original_->model, v.model);
    EXPECT_TRUE(d.same_nodes);
    EXPECT_EQ(d.added_beams, 0);
    EXPECT_EQ(d.changed_groups, (std::set<std::string>{g::kSuspender}));
    const double r = v.model.sections[v.model.trusses[0].section].EA /
                     original_->model.sections[original_->model.trusses[0].section].EA;
    EXPECT_NEAR(r, std::pow(dia / 0.10, 2), 1e-12);
  }
}

TEST_F(CfstArch, LongitudinalBeamsVariants) {
  const CfstArchParameters p0;
  int line_elements = 0;
  for (const auto& line : original_->deck.lines)
    line_elements += static_cast<int>(line.beams.size());
  {
    CfstArchParameters p;
    p.longitudinal_beams.kind = LongitudinalBeams::kSteel;
    const GeneratedBridge v = generate_cfst_arch(p);
    const Diff d = compare(original_->model, v.model);
    EXPECT_TRUE(d.same_nodes);
    EXPECT_EQ(d.added_beams, line_elements);  // one girder element along every slab element
    EXPECT_EQ(d.changed_groups, (std::set<std::string>{std::string("+") + g::kLongitudinalBeam}));
    const double hw = 2.5 - 2 * 0.03;
    const double area = 2 * 0.6 * 0.03 + hw * 0.016;
    const double dm = fem::total_mass(v.model) - fem::total_mass(original_->model);
    EXPECT_NEAR(dm, 7850.0 * area * 402.0 * p0.deck.strip_lines, 1e-6 * dm);
  }
  {
    CfstArchParameters p;
    p.longitudinal_beams.kind = LongitudinalBeams::kComposite;
    const GeneratedBridge v = generate_cfst_arch(p);
    const Diff d = compare(original_->model, v.model);
    EXPECT_TRUE(d.same_nodes);
    EXPECT_EQ(d.added_beams, 0);  // the strips become composite sections
    EXPECT_EQ(d.changed_groups, (std::set<std::string>{g::kSlab, g::kSlabJoint}));
    const double hw = 2.5 - 2 * 0.03;
    const double area = 2 * 0.6 * 0.03 + hw * 0.016;
    const double dm = fem::total_mass(v.model) - fem::total_mass(original_->model);
    EXPECT_NEAR(dm, 7850.0 * area * 402.0 * p0.deck.strip_lines, 1e-6 * dm);
  }
}

TEST_F(CfstArch, LanesAndProbe) {
  ASSERT_EQ(original_->lanes.size(), 4u);
  EXPECT_EQ(original_->lanes[0].name, "lane-1");
  for (const auto& l : original_->lanes)
    EXPECT_LE(std::abs(l.y), 0.5 * original_->deck.width - 1.0);
  ASSERT_EQ(original_->probes.size(), 1u);
  EXPECT_EQ(original_->probes[0].name, "main-span-centre");
  EXPECT_DOUBLE_EQ(original_->probes[0].x, 127.0 + 74.0);
  EXPECT_DOUBLE_EQ(original_->probes[0].y, 0.0);
  EXPECT_FALSE(original_->assumptions.empty());
}

TEST(CfstArchInput, InconsistentParametersAreRejected) {
  CfstArchParameters p;
  p.rise_to_span = {0.2, 0.05, 0.2};  // 7.4 m rise, springing 9 m below the deck
  EXPECT_THROW(generate_cfst_arch(p), InputError);
  p = {};
  p.deck.lane_y_m = {8.0};
  EXPECT_THROW(generate_cfst_arch(p), InputError);
  p = {};
  p.rise_to_span = {0.2, 0.2};
  EXPECT_THROW(generate_cfst_arch(p), InputError);
  p = {};
  p.ribs.concrete = "C99";
  try {
    generate_cfst_arch(p);
    ADD_FAILURE() << "unknown concrete accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key_path(), "bridge.ribs.concrete");
  }
}

// Frequencies and deflection of the original and the six Table 3 variants.
struct Response {
  std::vector<double> f;
  double w_truck = 0.0, w_point = 0.0;
  /// The truck's deflection at the probe by Maxwell-Betti: the sum over the wheels of the
  /// wheel load times the deflection under that wheel from a unit load at the probe.
  double w_truck_reciprocal = 0.0;
};
Response analyse(const GeneratedBridge& b) {
  const fem::AssembledModel sys = fem::assemble(b.model);
  fem::ModalRequest req;
  req.count = 10;
  const fem::ModalResult r = fem::modal_analysis(b.model, sys, req);
  Response out;
  for (int k = 0; k < r.frequency_hz.size(); ++k) out.f.push_back(r.frequency_hz[k]);
  // A three-axle truck of 300 kN (60 + 120 + 120 kN, axles 4.0 m and 1.4 m apart, track
  // 1.8 m, the lighter axle ahead) centred on the probe, and a 300 kN point load.
  const double xc = b.probes[0].x, yc = b.probes[0].y;
  auto field = [&](const std::vector<std::array<double, 3>>& wheels) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(b.model.dof_count());
    for (const auto& w : wheels) {
      const auto pw = fem::deck_point_weights(b.model, b.deck, w[0], w[1]);
      for (const auto& [dof, c] : pw.vertical) f[dof] -= c * w[2];
    }
    return Eigen::VectorXd(fem::solve_static(b.model, sys, f));
  };
  auto at = [&](const Eigen::VectorXd& u, double x, double y) {
    return fem::apply(fem::deck_point_weights(b.model, b.deck, x, y).vertical, u);
  };
  std::vector<std::array<double, 3>> truck;
  for (const auto& [dx, P] :
       std::vector<std::pair<double, double>>{{2.7, 60e3}, {-1.3, 120e3}, {-2.7, 120e3}})
    for (double dy : {-0.9, 0.9}) truck.push_back({xc + dx, yc + dy, 0.5 * P});
  out.w_truck = at(field(truck), xc, yc);
  const Eigen::VectorXd u_point = field({{xc, yc, 300e3}});
  out.w_point = at(u_point, xc, yc);
  for (const auto& w : truck) out.w_truck_reciprocal += w[2] / 300e3 * at(u_point, w[0], w[1]);
  return out;
}

TEST(CfstArchDynamics, FrequenciesAndTruckDeflection) {
  struct Case {
    const char* name;
    CfstArchParameters p;
  };
  std::vector<Case> cases(7);
  cases[0].name = "original";
  cases[1].name = "steel-longitudinal-beams";
  cases[1].p.longitudinal_beams.kind = LongitudinalBeams::kSteel;
  cases[2].name = "composite-longitudinal-beams";
  cases[2].p.longitudinal_beams.kind = LongitudinalBeams::kComposite;
  cases[3].name = "deck-0.30";
  cases[3].p.deck.thickness_m = 0.30;
  cases[4].name = "deck-0.35";
  cases[4].p.deck.thickness_m = 0.35;
  cases[5].name = "suspenders-0.15";
  cases[5].p.suspenders.diameter_m = 0.15;
  cases[6].name = "suspenders-0.20";
  cases[6].p.suspenders.diameter_m = 0.20;
  std::vector<Response> res;
  for (const auto& c : cases) {
    res.push_back(analyse(generate_cfst_arch(c.p)));
    const Response& r = res.back();
    // Recorded in the gtest output (XML/JSON properties), not printed.
    RecordProperty(fmt::format("{}_w_truck_mm", c.name), fmt::format("{:.3f}", r.w_truck * 1e3));
    RecordProperty(fmt::format("{}_w_point_mm", c.name), fmt::format("{:.3f}", r.w_point * 1e3));
    RecordProperty(fmt::format("{}_f_hz", c.name), fmt::format("{:.3f}", fmt::join(r.f, " ")));
    ASSERT_EQ(r.f.size(), 10u) << c.name;
    EXPECT_TRUE(std::is_sorted(r.f.begin(), r.f.end())) << c.name;
    // Maxwell-Betti (K symmetric, the same deck interpolation for loads and readings):
    // exact up to round-off of the sparse solve.
    EXPECT_NEAR(r.w_truck_reciprocal, r.w_truck, 1e-9 * std::abs(r.w_truck)) << c.name;
    // The wheels stand off the probe, where the deflection under a point load is largest:
    // the truck deflects the probe less than its whole weight on it would.
    EXPECT_LT(r.w_point, r.w_truck) << c.name;
    EXPECT_LT(r.w_truck, 0.0) << c.name;
  }
  const Response& o = res[0];
  // Published first frequencies of 100-200 m CFST arches lie around 0.4-1.5 Hz (first
  // lateral usually lowest; Chen & Wang 2009, cited in the assumptions). The mesh error of
  // the study's mesh is bounded by CfstArchMesh.StudyMeshAgainstTheFinerMesh below.
  EXPECT_GT(o.f[0], 0.4);
  EXPECT_LT(o.f[0], 1.5);
  // Every variant stiffens the deck: the static deflection drops.
  for (std::size_t k = 1; k < res.size(); ++k)
    EXPECT_GT(res[k].w_truck, o.w_truck) << cases[k].name;
}

// The study's mesh (7 strip lines, 1.5 m slab, 2.5 m rib elements) against the finer mesh
// of docs/mesh-convergence.md (9 lines, 0.75 m, 1.25 m) of the same structure: the
// frequencies converge from above (a displacement FE model with consistent mass; 0.2 %
// allowed, the 7- and 9-line grillages not being nested) and the study mesh is within
// 2.5 % on the lowest ten and within 1 % on the static truck and point-load deflections.
// Measured: frequencies +1.03, +0.16, +0.82, +1.07, +0.25, +0.14, +0.45, +2.25, +0.42,
// +1.75 %; w_truck -0.62 %, w_point -0.08 % (the study mesh is stiffer).
TEST(CfstArchMesh, StudyMeshAgainstTheFinerMesh) {
  CfstArchParameters fine;
  fine.deck.strip_lines = 9;
  fine.deck.element_length_m = 0.75;
  fine.mesh.rib_element_m = 1.25;
  const Response s = analyse(generate_cfst_arch(CfstArchParameters{}));
  const Response f = analyse(generate_cfst_arch(fine));
  ASSERT_EQ(s.f.size(), 10u);
  ASSERT_EQ(f.f.size(), 10u);
  for (std::size_t i = 0; i < s.f.size(); ++i) {
    const double rel = (s.f[i] - f.f[i]) / f.f[i];
    RecordProperty(fmt::format("mode{}_study_minus_fine_pct", i + 1),
                   fmt::format("{:+.3f}", 100 * rel));
    EXPECT_GT(rel, -0.002) << "mode " << i + 1 << ": " << s.f[i] << " Hz against " << f.f[i];
    EXPECT_LT(rel, 0.025) << "mode " << i + 1 << ": " << s.f[i] << " Hz against " << f.f[i];
  }
  RecordProperty("w_truck_study_minus_fine_pct",
                 fmt::format("{:+.3f}", 100 * (s.w_truck - f.w_truck) / f.w_truck));
  EXPECT_NEAR(s.w_truck, f.w_truck, 0.01 * std::abs(f.w_truck));
  EXPECT_NEAR(s.w_point, f.w_point, 0.01 * std::abs(f.w_point));
}

}  // namespace
}  // namespace vbi::bridges

namespace vbi::bridges {
namespace {

bool any_contains(const std::vector<std::string>& v, const std::string& what) {
  for (const auto& s : v)
    if (s.find(what) != std::string::npos) return true;
  return false;
}

// The written assumptions follow the parameters (issue 16 item 4): lane count and width
// from lane_y_m, the main span's depth ratio from the spans and the rib depth, and the
// steel grade from the rib's material.
TEST(CfstArchAssumptions, FollowTheParameters) {
  CfstArchParameters p;
  p.deck.lane_y_m = {-3.5, 0.0, 3.5};
  p.ribs.height_m = 3.7;  // 148 / 3.7 = 40
  const auto a = generate_cfst_arch(p).assumptions;
  EXPECT_TRUE(any_contains(a, "3 lanes of 3.5 m"));
  EXPECT_FALSE(any_contains(a, "four 3.75 m lanes"));
  EXPECT_TRUE(any_contains(a, "about span/40 for the main span, within the 1/40-1/70"));
  EXPECT_TRUE(any_contains(a, "Q345 steel and C50 core"));
  p.ribs.height_m = 1.48;  // span/100: outside the typical range, and the text says so
  p.deck.lane_y_m = {-2.0, 3.0};
  p.ribs.concrete = "C40";
  const auto b = generate_cfst_arch(p).assumptions;
  EXPECT_TRUE(any_contains(b, "about span/100 for the main span, outside the 1/40-1/70"));
  EXPECT_TRUE(any_contains(b, "2 lanes of 5 m"));
  EXPECT_TRUE(any_contains(b, "Q345 steel and C40 core"));
  const auto d = generate_cfst_arch(CfstArchParameters{}).assumptions;
  EXPECT_TRUE(any_contains(d, "4 lanes of 3.75 m"));
  EXPECT_TRUE(any_contains(d, "about span/57"));  // 148 / 2.6 = 56.9
}

}  // namespace
}  // namespace vbi::bridges

namespace vbi::bridges {
namespace {

double figure(const GeneratedBridge& b, const std::string& name) {
  for (const auto& f : b.figures)
    if (f.name == name) return f.value;
  ADD_FAILURE() << "no figure " << name;
  return 0.0;
}

std::vector<double> lowest_frequencies(const GeneratedBridge& b, int n) {
  const fem::AssembledModel sys = fem::assemble(b.model);
  fem::ModalRequest r;
  r.count = n;
  const fem::ModalResult m = fem::modal_analysis(b.model, sys, r);
  return {m.frequency_hz.data(), m.frequency_hz.data() + m.frequency_hz.size()};
}

// Mesh convergence on a cheap pair (docs/mesh-convergence.md): the bridge of
// tests/simulation/data/arch-coarse.toml (cross beams 10 m apart) meshed with 3 strip lines,
// 5 m slab and 5 m rib elements, and again with 5 lines, 2.5 m and 2.5 m. Mesh keys must
// not change the structure (same cross beams, suspenders, columns, mass). The lowest ten
// frequencies of the coarse mesh lie above the finer one's (a displacement FE model with
// consistent mass converges from above on a refined mesh; 0.2 % allowed for the grillage,
// whose 3-line and 5-line forms are not nested) and within 4 % of them (measured: up to
// 3.4 %, on the rib modes, whose 5 m chords cut the catenary short).
TEST(CfstArchMesh, LowestFrequenciesConvergeAndTheStructureStays) {
  CfstArchParameters coarse;
  coarse.cross_beams.spacing_m = 10.0;
  coarse.deck.strip_lines = 3;
  coarse.deck.element_length_m = 5.0;
  coarse.mesh.rib_element_m = 5.0;
  CfstArchParameters fine = coarse;
  fine.deck.strip_lines = 5;
  fine.deck.element_length_m = 2.5;
  fine.mesh.rib_element_m = 2.5;
  const GeneratedBridge a = generate_cfst_arch(coarse), b = generate_cfst_arch(fine);
  for (const char* f :
       {"cross beams", "suspenders", "columns on the ribs", "bracing members", "bearings"})
    EXPECT_EQ(figure(a, f), figure(b, f)) << f;
  // Only the rib's chords change: 5 m chords are shorter than the 2.5 m ones (measured
  // 0.18 t of 15,495 t).
  EXPECT_NEAR(figure(a, "total mass"), figure(b, "total mass"), 2e-5 * figure(b, "total mass"));
  EXPECT_LT(figure(a, "total mass"), figure(b, "total mass"));
  EXPECT_GT(b.model.dof_count(), 2 * a.model.dof_count());
  const auto fa = lowest_frequencies(a, 10), fb = lowest_frequencies(b, 10);
  ASSERT_EQ(fa.size(), 10u);
  ASSERT_EQ(fb.size(), 10u);
  for (std::size_t i = 0; i < fa.size(); ++i) {
    const double rel = (fa[i] - fb[i]) / fb[i];
    RecordProperty(fmt::format("mode{}_coarse_minus_fine_pct", i + 1),
                   fmt::format("{:+.3f}", 100 * rel));
    EXPECT_GT(rel, -0.002) << "mode " << i + 1 << ": " << fa[i] << " Hz against " << fb[i];
    EXPECT_LT(rel, 0.04) << "mode " << i + 1 << ": " << fa[i] << " Hz against " << fb[i];
  }
}

}  // namespace
}  // namespace vbi::bridges
