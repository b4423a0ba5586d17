#include "vbi/bridges/cfst_arch.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <utility>

#include "vbi/core/error.h"
#include "vbi/fem/section.h"

namespace vbi::bridges {
namespace {

using Eigen::Vector3d;
namespace g = cfst_groups;

[[noreturn]] void bad(const std::string& key, const std::string& message) {
  throw InputError(SourceLocation{}, "bridge." + key, message);
}

void require(bool ok, const std::string& key, const std::string& message) {
  if (!ok) bad(key, message);
}

fem::Material preset(const std::string& name, const std::string& key) {
  try {
    return fem::material_preset(name);
  } catch (const InputError& e) {
    bad(key, e.detail().empty() ? e.what() : e.detail());
  }
}

void check_parameters(const CfstArchParameters& p) {
  require(!p.spans_m.empty() && p.spans_m.size() <= 20, "spans_m", "give between 1 and 20 spans");
  require(p.rise_to_span.size() == p.spans_m.size(), "rise_to_span",
          fmt::format("needs one ratio per span ({} spans, {} ratios)", p.spans_m.size(),
                      p.rise_to_span.size()));
  require(p.springing_below_deck_m > 0.0, "springing_below_deck_m",
          "a half-through arch springs below the deck: must be > 0");
  for (std::size_t i = 0; i < p.spans_m.size(); ++i) {
    const double L = p.spans_m[i], r = p.rise_to_span[i];
    require(L > 0.0, fmt::format("spans_m[{}]", i), "a span must be > 0 m");
    require(r > 0.0 && r < 0.5, fmt::format("rise_to_span[{}]", i), "must be in (0, 0.5)");
    // The crown must stand clear above the deck, or there is nothing to hang it from.
    require(
        r * L > p.springing_below_deck_m + 2.0 * p.suspenders.min_length_m,
        fmt::format("rise_to_span[{}]", i),
        fmt::format("rise {:.2f} m of span {} does not clear the deck {} m above the springings",
                    r * L, i + 1, p.springing_below_deck_m));
    require(L / p.cross_beams.spacing_m >= 4.0, "cross_beams.spacing_m",
            fmt::format("span {} ({} m) needs at least 4 panels", i + 1, L));
  }
  require(p.axis == ArchAxis::kParabola || p.arch_axis_coefficient >= 1.0, "arch_axis_coefficient",
          "must be >= 1");
  require(p.rib_spacing_m > 0.0, "rib_spacing_m", "must be > 0");
  require(p.cross_beams.spacing_m > 0.0, "cross_beams.spacing_m", "must be > 0");
  const auto& d = p.deck;
  require(d.thickness_m > 0.0, "deck.thickness_m", "must be > 0");
  require(d.strip_lines >= 2 && d.strip_lines <= 41, "deck.strip_lines", "must be in [2, 41]");
  require(d.joint_width_m > 0.0 && d.joint_width_m < 0.5 * p.cross_beams.spacing_m,
          "deck.joint_width_m", "must be > 0 and less than half the cross-beam spacing");
  require(d.joint_stiffness_ratio > 0.0 && d.joint_stiffness_ratio <= 1.0,
          "deck.joint_stiffness_ratio", "must be in (0, 1]");
  require(d.element_length_m > 0.0, "deck.element_length_m", "must be > 0");
  require(d.carriageway_width_m > 0.0 && d.carriageway_width_m <= p.rib_spacing_m,
          "deck.carriageway_width_m", "must be > 0 and not wider than the rib spacing");
  require(!d.lane_y_m.empty(), "deck.lane_y_m", "name at least one lane");
  for (std::size_t i = 0; i < d.lane_y_m.size(); ++i)
    // A truck track is about 1.8 m wide: its wheels must stay on the carriageway.
    require(std::abs(d.lane_y_m[i]) <= 0.5 * d.carriageway_width_m - 1.0,
            fmt::format("deck.lane_y_m[{}]", i),
            fmt::format("lane centre {} m must lie at least 1 m inside the {} m carriageway",
                        d.lane_y_m[i], d.carriageway_width_m));
  require(p.suspenders.diameter_m > 0.0, "suspenders.diameter_m", "must be > 0");
  require(p.suspenders.modulus_pa > 0.0, "suspenders.modulus_pa", "must be > 0");
  require(p.suspenders.min_length_m > 0.0, "suspenders.min_length_m", "must be > 0");
  require(p.bracing.every_n_stations >= 1, "bracing.every_n_stations", "must be >= 1");
  require(p.mesh.rib_element_m > 0.0, "mesh.rib_element_m", "must be > 0");
  require(p.piers.bearing_gap_m > 0.0 && p.piers.bearing_gap_m < p.springing_below_deck_m,
          "piers.bearing_gap_m", "must be > 0 and less than the springing depth");
}

double length(const fem::Model& m, int i, int j) {
  return (m.nodes[j].position - m.nodes[i].position).norm();
}

/// A cross-beam station: where a cross beam spans between the two rib planes.
struct Station {
  double x = 0.0;
  int span = -1;   ///< span whose rib is below or above it; -1 at abutments and piers
  double s = 0.0;  ///< abscissa inside that span
  bool abutment = false, pier = false;
};

/// Section ids of the members. Sections are numbered in the order they are created, so
/// the steps create them in a fixed order.
struct SectionIds {
  int rib = -1, brace = -1, suspender = -1, cross = -1, column = -1, pier = -1, cap = -1;
  std::vector<int> slab, joint;  ///< per slab strip line
  std::vector<int> girder;       ///< per line; -1 without steel longitudinal beams
};

/// Builds the arch in steps (issue 16 item 4): sections, stations, deck, supports, ribs,
/// lanes and probes, description. Each step reads only what the steps before it
/// produced; the order of the steps fixes the node, section and element numbering.
class ArchBuilder {
 public:
  explicit ArchBuilder(const CfstArchParameters& params)
      : p(params), n_spans(static_cast<int>(p.spans_m.size())), B(p.rib_spacing_m) {}

  GeneratedBridge build() && {
    make_sections();
    lay_out_stations();
    build_deck();
    build_supports();
    build_ribs();
    name_lanes_and_probes();
    write_figures();
    write_assumptions();
    return std::move(out);
  }

 private:
  // ---- model primitives ----------------------------------------------------------------
  int node(const Vector3d& x) {
    m.nodes.push_back({x});
    return static_cast<int>(m.nodes.size()) - 1;
  }
  int section(fem::Section s) {
    auto it = section_index.find(s.name);
    if (it != section_index.end()) return it->second;
    m.sections.push_back(std::move(s));
    const int id = static_cast<int>(m.sections.size()) - 1;
    section_index.emplace(m.sections.back().name, id);
    return id;
  }
  int beam(int i, int j, int sec, const Vector3d& orientation, const char* group) {
    fem::Beam b;
    b.node_i = i;
    b.node_j = j;
    b.section = sec;
    b.orientation = orientation;
    b.group = group;
    m.beams.push_back(std::move(b));
    return static_cast<int>(m.beams.size()) - 1;
  }
  /// A straight member from node a to node b split into n beams; returns the node chain.
  std::vector<int> chain(int a, int b, int n, int sec, const Vector3d& orientation,
                         const char* group) {
    std::vector<int> nodes{a};
    const Vector3d xa = m.nodes[a].position, xb = m.nodes[b].position;
    for (int k = 1; k < n; ++k) nodes.push_back(node(xa + (xb - xa) * (double(k) / n)));
    nodes.push_back(b);
    for (int k = 0; k < n; ++k) beam(nodes[k], nodes[k + 1], sec, orientation, group);
    return nodes;
  }
  double rib_y(int r) const { return r == 0 ? -0.5 * B : 0.5 * B; }
  /// Deck node on the rib plane r (the edge strip line) at station k.
  int deck_edge_node(int k, int r) const { return st_node[k][r == 0 ? 0 : p.deck.strip_lines - 1]; }

  void make_sections();
  fem::Section strip(const std::string& name, const fem::Material& mat, double width) const;
  int transverse_section(double width);
  void lay_out_stations();
  void build_deck();
  void build_supports();
  void build_ribs();
  void name_lanes_and_probes();
  void write_figures();
  void write_assumptions();

  const CfstArchParameters& p;
  const int n_spans;
  const double B;  ///< m, rib spacing
  GeneratedBridge out;
  fem::Model& m = out.model;
  std::map<std::string, int> section_index;

  // make_sections
  SectionIds sec;
  std::vector<double> line_y, line_b;  ///< strip lines: Y and tributary width (m)
  fem::Material slab_stiffness_only;   ///< massless slab concrete of the transverse strips
  // lay_out_stations
  std::vector<double> span_start;  ///< m, X of each span's first springing, and the end
  std::vector<Station> stations;
  std::vector<int> span_panels, span_first_station;
  // build_deck
  std::vector<std::vector<int>> st_node;  ///< [station][line]
  // build_supports
  std::vector<std::array<int, 2>> springing;  ///< [span i (n_spans: the end)][rib]
  int bearings = 0;
  // build_ribs
  int suspenders = 0, columns = 0, ties = 0, braces = 0;
  std::vector<int> rib_nodes_all;
  // name_lanes_and_probes
  int main_span = 0;
  // write_figures
  double gamma = 1.0;  ///< slab joint fixity factor of the main span
};

// ---- sections ------------------------------------------------------------------------
void ArchBuilder::make_sections() {
  const fem::Material rib_steel = preset(p.ribs.steel, "ribs.steel");
  const fem::Material rib_concrete = preset(p.ribs.concrete, "ribs.concrete");
  const fem::Material slab_concrete = preset(p.deck.concrete, "deck.concrete");
  const fem::Material beam_concrete = preset(p.cross_beams.concrete, "cross_beams.concrete");
  const fem::Material column_concrete = preset(p.columns.concrete, "columns.concrete");
  const fem::Material pier_concrete = preset(p.piers.concrete, "piers.concrete");
  const fem::Material brace_steel = preset(p.bracing.steel, "bracing.steel");
  const fem::Material girder_steel = preset(p.longitudinal_beams.steel, "longitudinal_beams.steel");

  fem::Section rib_section =
      p.ribs.section == RibSection::kFourTube
          ? fem::four_tube_cfst_section("rib", rib_steel, rib_concrete, p.ribs.tube_diameter_m,
                                        p.ribs.tube_wall_m, p.ribs.width_m, p.ribs.height_m,
                                        p.ribs.lacing_plate_m)
          : fem::dumbbell_cfst_section("rib", rib_steel, rib_concrete, p.ribs.tube_diameter_m,
                                       p.ribs.tube_wall_m, p.ribs.height_m, p.ribs.web_thickness_m,
                                       p.ribs.webs_filled);
  rib_section = fem::with_added_mass(rib_section, p.ribs.lacing_mass_kg_m);
  sec.rib = section(rib_section);
  sec.brace = section(fem::hollow_circle_section("rib-brace", brace_steel,
                                                 p.bracing.tube_diameter_m, p.bracing.tube_wall_m));
  // Suspender: an axial member of effective steel area pi d^2 / 4 and modulus E.
  const double a_susp = std::numbers::pi * p.suspenders.diameter_m * p.suspenders.diameter_m / 4.0;
  fem::Section susp;
  susp.name = "suspender";
  susp.EA = p.suspenders.modulus_pa * a_susp;
  susp.mass_per_length = p.suspenders.density_kg_m3 * a_susp;
  susp.area = a_susp;
  susp.shape.kind = fem::ShapeKind::kCircle;
  susp.shape.diameter = susp.shape.width = susp.shape.height = p.suspenders.diameter_m;
  // The beam-only fields are not used by trusses but validate() may look at them.
  susp.EIy = susp.EIz =
      p.suspenders.modulus_pa * std::numbers::pi * std::pow(p.suspenders.diameter_m, 4) / 64.0;
  susp.GJ = susp.EIy / 1.3;
  sec.suspender = section(susp);
  sec.cross = section(fem::rectangle_section("cross-beam", beam_concrete, p.cross_beams.width_m,
                                             p.cross_beams.height_m));
  // Column: local y = Z x X = -Y (across), local z = X (along the bridge).
  sec.column = section(
      fem::rectangle_section("column", column_concrete, p.columns.width_m, p.columns.depth_m));
  sec.pier =
      section(fem::rectangle_section("pier", pier_concrete, p.piers.depth_m, p.piers.width_m));
  sec.cap = section(
      fem::rectangle_section("pier-cap", pier_concrete, p.piers.cap_width_m, p.piers.cap_height_m));

  // Slab grillage (Hambly, Bridge Deck Behaviour, 2nd ed., 1991, sec. 5.3): strip lines
  // from rib to rib, each carrying the slab of its tributary width.
  const int n_lines = p.deck.strip_lines;
  const double line_dy = B / (n_lines - 1);
  line_y.resize(n_lines);
  line_b.resize(n_lines);
  for (int l = 0; l < n_lines; ++l) {
    line_y[l] = -0.5 * B + l * line_dy;
    line_b[l] = (l == 0 || l == n_lines - 1) ? 0.5 * line_dy : line_dy;
  }
  const double pavement_kg_m2 = p.deck.pavement_thickness_m * p.deck.pavement_density_kg_m3;
  sec.slab.assign(n_lines, -1);
  sec.joint.assign(n_lines, -1);
  sec.girder.assign(n_lines, -1);
  const LongitudinalBeams lb = p.longitudinal_beams.kind;
  const auto& gp = p.longitudinal_beams;
  const double t = p.deck.thickness_m;
  for (int l = 0; l < n_lines; ++l) {
    const double added =
        pavement_kg_m2 * line_b[l] + ((l == 0 || l == n_lines - 1) ? p.deck.edge_mass_kg_m : 0.0);
    if (lb == LongitudinalBeams::kComposite) {
      // Girder and slab act together through shear connectors and are continuous over
      // the cross beams, so the weak joint no longer governs (scheme 1 of Table 3).
      fem::Section c = fem::composite_girder_section(
          fmt::format("deck-composite-{}", l), girder_steel, slab_concrete, gp.height_m,
          gp.flange_width_m, gp.web_thickness_m, gp.flange_thickness_m, line_b[l], t);
      c = fem::with_added_mass(c, added);
      sec.slab[l] = sec.joint[l] = section(c);
      continue;
    }
    fem::Section s = fem::with_added_mass(
        strip(fmt::format("deck-slab-{}", l), slab_concrete, line_b[l]), added);
    fem::Section j = s;
    j.name = fmt::format("deck-slab-joint-{}", l);
    j.EIy *= p.deck.joint_stiffness_ratio;
    sec.slab[l] = section(s);
    sec.joint[l] = section(j);
    if (lb == LongitudinalBeams::kSteel)
      sec.girder[l] = section(fem::i_girder_section("longitudinal-beam", girder_steel, gp.height_m,
                                                    gp.flange_width_m, gp.web_thickness_m,
                                                    gp.flange_thickness_m));
  }
  // Transverse strips carry stiffness only: all the slab mass is on the longitudinal lines.
  slab_stiffness_only = fem::make_material(slab_concrete.name + "-massless", slab_concrete.E,
                                           slab_concrete.E / (2.0 * slab_concrete.G) - 1.0, 0.0);
}

// A slab strip of width b and thickness t (Hambly 1991, sec. 5.3): I = b t^3 / 12 and
// torsion constant J = b t^3 / 6 (half the plate's twisting stiffness to each direction).
// In-plane the strip keeps I = t b^3 / 12.
fem::Section ArchBuilder::strip(const std::string& name, const fem::Material& mat,
                                double width) const {
  const double t = p.deck.thickness_m;
  fem::Section s = fem::generic_section(name, mat, width * t, width * t * t * t / 12.0,
                                        t * width * width * width / 12.0, width * t * t * t / 6.0);
  // Only the strip's own twist: the slab's rotation about X is carried by the
  // translations of the neighbouring lines, so the b^3 term would count it twice.
  s.polar_inertia_per_length = mat.density * width * t * t * t / 12.0;
  return s;
}

int ArchBuilder::transverse_section(double width) {
  return section(
      strip(fmt::format("deck-slab-transverse-{:.4f}", width), slab_stiffness_only, width));
}

// ---- stations --------------------------------------------------------------------------
void ArchBuilder::lay_out_stations() {
  span_start.assign(n_spans + 1, 0.0);
  for (int i = 0; i < n_spans; ++i) span_start[i + 1] = span_start[i] + p.spans_m[i];
  span_panels.resize(n_spans);
  span_first_station.resize(n_spans);
  for (int i = 0; i < n_spans; ++i) {
    // An even number of panels puts a cross beam at the crown and keeps the layout
    // symmetric about it.
    const int n =
        2 *
        std::max(2, static_cast<int>(std::lround(0.5 * p.spans_m[i] / p.cross_beams.spacing_m)));
    span_panels[i] = n;
    if (i == 0) stations.push_back({span_start[0], -1, 0.0, true, false});
    span_first_station[i] = static_cast<int>(stations.size()) - 1;  // its first springing
    for (int k = 1; k <= n; ++k) {
      Station st;
      st.x = span_start[i] + p.spans_m[i] * k / n;
      if (k < n) {
        st.span = i;
        st.s = p.spans_m[i] * k / n;
      } else {
        st.abutment = (i == n_spans - 1);
        st.pier = !st.abutment;
      }
      stations.push_back(st);
    }
  }
}

// ---- deck: station nodes, cross beams, slab lines ----------------------------------------
void ArchBuilder::build_deck() {
  const Vector3d ez = Vector3d::UnitZ();
  const int n_lines = p.deck.strip_lines;
  const int n_st = static_cast<int>(stations.size());
  st_node.assign(n_st, std::vector<int>(n_lines));
  for (int k = 0; k < n_st; ++k)
    for (int l = 0; l < n_lines; ++l) st_node[k][l] = node({stations[k].x, line_y[l], 0.0});
  for (int k = 0; k < n_st; ++k)
    for (int l = 0; l + 1 < n_lines; ++l)
      beam(st_node[k][l], st_node[k][l + 1], sec.cross, ez, g::kCrossBeam);

  fem::Deck& deck = out.deck;
  deck.lines.resize(n_lines);
  for (int l = 0; l < n_lines; ++l) deck.lines[l].y = line_y[l];
  const double e = p.deck.joint_width_m;
  for (int k = 0; k + 1 < n_st; ++k) {
    const double x0 = stations[k].x, x1 = stations[k + 1].x, P = x1 - x0;
    const int n_sub =
        std::max(1, static_cast<int>(std::ceil((P - e) / p.deck.element_length_m - 1e-9)));
    const double h = (P - e) / n_sub;
    // Positions of the panel's own nodes: joint ends and the interior points.
    std::vector<double> xs{x0 + 0.5 * e};
    for (int j = 1; j < n_sub; ++j) xs.push_back(x0 + 0.5 * e + j * h);
    xs.push_back(x1 - 0.5 * e);
    std::vector<std::vector<int>> own(xs.size(), std::vector<int>(n_lines));
    for (std::size_t j = 0; j < xs.size(); ++j)
      for (int l = 0; l < n_lines; ++l) own[j][l] = node({xs[j], line_y[l], 0.0});
    for (int l = 0; l < n_lines; ++l) {
      std::vector<int> seq{st_node[k][l]};
      for (std::size_t j = 0; j < xs.size(); ++j) seq.push_back(own[j][l]);
      seq.push_back(st_node[k + 1][l]);
      for (std::size_t q = 0; q + 1 < seq.size(); ++q) {
        const bool joint = (q == 0 || q + 2 == seq.size());
        const int id = beam(seq[q], seq[q + 1], joint ? sec.joint[l] : sec.slab[l], ez,
                            joint ? g::kSlabJoint : g::kSlab);
        deck.lines[l].beams.push_back(id);
        if (sec.girder[l] >= 0) beam(seq[q], seq[q + 1], sec.girder[l], ez, g::kLongitudinalBeam);
      }
    }
    for (std::size_t j = 0; j < xs.size(); ++j) {
      const double w = (j == 0 || j + 1 == xs.size()) ? 0.5 * e + 0.5 * h : h;
      const int s = transverse_section(w);
      for (int l = 0; l + 1 < n_lines; ++l)
        beam(own[j][l], own[j][l + 1], s, ez, g::kSlabTransverse);
    }
  }
  deck.x_start = stations.front().x;
  deck.x_end = stations.back().x;
  deck.width = p.deck.carriageway_width_m;
  deck.surface_z_offset = 0.5 * p.deck.thickness_m + p.deck.pavement_thickness_m;
}

// ---- piers, abutment springings and bearings -----------------------------------------------
void ArchBuilder::build_supports() {
  const Vector3d ex = Vector3d::UnitX(), ez = Vector3d::UnitZ();
  const int n_st = static_cast<int>(stations.size());
  springing.resize(n_spans + 1);
  for (int i = 0; i <= n_spans; ++i) {
    const double x = span_start[i];
    const bool abutment = (i == 0 || i == n_spans);
    const int station = (i == n_spans) ? n_st - 1 : span_first_station[i];
    for (int r = 0; r < 2; ++r) {
      const int sp = node({x, rib_y(r), -p.springing_below_deck_m});
      springing[i][r] = sp;
      const int deck_node = deck_edge_node(station, r);
      fem::Spring bearing;
      bearing.group = g::kBearing;
      bearing.stiffness = {
          p.bearings.longitudinal_n_m, p.bearings.lateral_n_m, p.bearings.vertical_n_m, 0, 0, 0};
      if (abutment) {
        // Hingeless arch springing into a massive abutment: fully fixed.
        m.supports.push_back({sp, fem::kAllDofs});
        bearing.node_i = deck_node;  // deck end on abutment bearings (to ground)
      } else {
        const int base = node({x, rib_y(r), -p.springing_below_deck_m - p.piers.height_m});
        m.supports.push_back({base, fem::kAllDofs});
        const int n_pier = std::max(2, static_cast<int>(std::ceil(p.piers.height_m / 4.0)));
        chain(base, sp, n_pier, sec.pier, ex, g::kPier);
        const int head = node({x, rib_y(r), -p.piers.bearing_gap_m});
        chain(sp, head, 2, sec.pier, ex, g::kPier);
        bearing.node_i = head;
        bearing.node_j = deck_node;
      }
      m.springs.push_back(bearing);
      ++bearings;
    }
    if (!abutment) chain(springing[i][0], springing[i][1], 2, sec.cap, ez, g::kPierCap);
  }
}

// ---- ribs, suspenders, columns, rigid ties, bracing ----------------------------------------
void ArchBuilder::build_ribs() {
  const Vector3d ex = Vector3d::UnitX(), ez = Vector3d::UnitZ();
  for (int i = 0; i < n_spans; ++i) {
    const int n = span_panels[i];
    const int k0 = span_first_station[i];
    // rib_at[j][r]: rib node under/over station k0 + j.
    std::vector<std::array<int, 2>> rib_at(n + 1);
    for (int r = 0; r < 2; ++r) {
      rib_at[0][r] = springing[i][r];
      rib_at[n][r] = springing[i + 1][r];
      for (int j = 1; j < n; ++j)
        rib_at[j][r] =
            node({stations[k0 + j].x, rib_y(r), cfst_arch_axis_z(p, i, stations[k0 + j].s)});
      for (int j = 0; j < n; ++j) {
        const double s0 = p.spans_m[i] * j / n, s1 = p.spans_m[i] * (j + 1) / n;
        const double chord = length(m, rib_at[j][r], rib_at[j + 1][r]);
        const int sub =
            std::max(1, static_cast<int>(std::ceil(chord / p.mesh.rib_element_m - 1e-9)));
        int prev = rib_at[j][r];
        for (int q = 1; q <= sub; ++q) {
          int next = rib_at[j + 1][r];
          if (q < sub) {
            const double s = s0 + (s1 - s0) * q / sub;
            next = node({span_start[i] + s, rib_y(r), cfst_arch_axis_z(p, i, s)});
          }
          beam(prev, next, sec.rib, ez, g::kRib);
          rib_nodes_all.push_back(next);
          prev = next;
        }
      }
    }
    std::vector<int> brace_mid(n + 1, -1);
    for (int j = 1; j < n; ++j) {
      const double z = cfst_arch_axis_z(p, i, stations[k0 + j].s);
      for (int r = 0; r < 2; ++r) {
        const int deck_node = deck_edge_node(k0 + j, r);
        const int rib = rib_at[j][r];
        if (z >= p.suspenders.min_length_m) {
          fem::Truss tr;
          tr.node_i = deck_node;
          tr.node_j = rib;
          tr.section = sec.suspender;
          tr.group = g::kSuspender;
          m.trusses.push_back(tr);
          ++suspenders;
        } else if (z <= -p.suspenders.min_length_m) {
          const int sub = -z > 5.0 ? 2 : 1;
          chain(rib, deck_node, sub, sec.column, ex, g::kColumn);
          ++columns;
        } else {
          // Where the rib passes through the deck plane the cross beam is built into it.
          m.rigid_links.push_back({rib, deck_node, fem::kAllDofs});
          ++ties;
        }
      }
      // Braces symmetric about the crown, only with traffic clearance beneath.
      const int from_crown = std::abs(2 * j - n) / 2;
      if (z >= p.bracing.clearance_m && from_crown % p.bracing.every_n_stations == 0) {
        const std::vector<int> c = chain(rib_at[j][0], rib_at[j][1], 2, sec.brace, ez, g::kBracing);
        brace_mid[j] = c[1];
        ++braces;
      }
    }
    if (p.bracing.pattern == BracingPattern::kK) {
      // K bracing in the plane of the ribs: from each brace's midpoint to both rib
      // nodes at the next brace towards the crown, so the panels are triangulated.
      std::vector<int> at;
      for (int j = 0; j <= n; ++j)
        if (brace_mid[j] >= 0) at.push_back(j);
      for (std::size_t q = 0; q + 1 < at.size(); ++q) {
        const bool left_half = 2 * at[q + 1] <= n;
        const int from = left_half ? at[q] : at[q + 1];
        const int to = left_half ? at[q + 1] : at[q];
        for (int r = 0; r < 2; ++r) {
          beam(brace_mid[from], rib_at[to][r], sec.brace, ez, g::kBracing);
          ++braces;
        }
      }
    }
  }
}

// ---- lanes, probes, node sets --------------------------------------------------------------
void ArchBuilder::name_lanes_and_probes() {
  for (std::size_t i = 0; i < p.deck.lane_y_m.size(); ++i)
    out.lanes.push_back({fmt::format("lane-{}", i + 1), p.deck.lane_y_m[i]});
  // The main span: the longest, and of equally long ones the one nearest the middle.
  main_span = 0;
  for (int i = 1; i < n_spans; ++i) {
    const double mid = 0.5 * (n_spans - 1);
    if (p.spans_m[i] > p.spans_m[main_span] ||
        (p.spans_m[i] == p.spans_m[main_span] && std::abs(i - mid) < std::abs(main_span - mid)))
      main_span = i;
  }
  const double x_mid = span_start[main_span] + 0.5 * p.spans_m[main_span];
  out.probes.push_back({"main-span-centre", x_mid, 0.0});
  std::vector<int> deck_nodes;
  for (const auto& line : out.deck.lines)
    for (int id : line.beams) deck_nodes.push_back(m.beams[id].node_i);
  m.node_sets["deck"] = deck_nodes;
  m.node_sets["rib"] = rib_nodes_all;
}

// ---- description: figures ------------------------------------------------------------------
void ArchBuilder::write_figures() {
  out.kind = "cfst-arch";
  auto fig = [&](std::string name, double v, std::string unit) {
    out.figures.push_back({std::move(name), v, std::move(unit)});
  };
  for (int i = 0; i < n_spans; ++i) {
    fig(fmt::format("span {}", i + 1), p.spans_m[i], "m");
    fig(fmt::format("rise of span {}", i + 1), p.rise_to_span[i] * p.spans_m[i], "m");
    fig(fmt::format("cross-beam spacing in span {}", i + 1), p.spans_m[i] / span_panels[i], "m");
  }
  fig("total length", span_start.back(), "m");
  fig("rib spacing", B, "m");
  fig("cross beams", static_cast<double>(stations.size()), "");
  fig("suspenders", suspenders, "");
  fig("columns on the ribs", columns, "");
  fig("rib-deck rigid ties", ties, "");
  fig("bracing members", braces, "");
  fig("bearings", bearings, "");
  std::map<std::string, double> group_mass;
  for (const auto& beam : m.beams)
    group_mass[beam.group] +=
        m.sections[beam.section].mass_per_length * length(m, beam.node_i, beam.node_j);
  for (const auto& tr : m.trusses)
    group_mass[tr.group] +=
        m.sections[tr.section].mass_per_length * length(m, tr.node_i, tr.node_j);
  const double total = std::accumulate(group_mass.begin(), group_mass.end(), 0.0,
                                       [](double a, const auto& kv) { return a + kv.second; });
  fig("total mass", total / 1000.0, "t");
  fig("deck mass (slab, pavement, edges, longitudinal beams)",
      (group_mass[g::kSlab] + group_mass[g::kSlabJoint] + group_mass[g::kLongitudinalBeam]) /
          1000.0,
      "t");
  fig("cross-beam mass", group_mass[g::kCrossBeam] / 1000.0, "t");
  fig("rib mass (both ribs)", group_mass[g::kRib] / 1000.0, "t");
  fig("nodes", static_cast<double>(m.nodes.size()), "");
  fig("degrees of freedom (before constraints)", m.dof_count(), "");
  fig("beam elements", static_cast<double>(m.beams.size()), "");
  fig("truss elements", static_cast<double>(m.trusses.size()), "");
  const double P_main = p.spans_m[main_span] / span_panels[main_span];
  // Equivalent fixity factor of the slab joint, gamma = 1 / (1 + 3 EI / (k L)) with the
  // joint's rotational stiffness k = ratio EI / e (semi-rigid joint; Monforton & Wu,
  // J. Struct. Div. ASCE 89(ST6), 1963): 0 is a hinge, 1 full continuity.
  gamma = p.longitudinal_beams.kind == LongitudinalBeams::kComposite
              ? 1.0
              : 1.0 / (1.0 + 3.0 * p.deck.joint_width_m / (p.deck.joint_stiffness_ratio * P_main));
  fig("slab joint fixity factor (main span)", gamma, "");
}

// ---- description: assumptions, written from the parameters ---------------------------------
void ArchBuilder::write_assumptions() {
  const LongitudinalBeams lb = p.longitudinal_beams.kind;
  const auto& gp = p.longitudinal_beams;
  auto say = [&](std::string s) { out.assumptions.push_back(std::move(s)); };
  say("The paper (section 4) gives spans 127 + 148 + 127 m, a 0.25 m deck on cross beams with "
      "concrete only at the "
      "joints and no longitudinal beams, and 0.10 m suspenders; every other dimension below is an "
      "assumption.");
  say(
      fmt::format("Arch axis: {} with m = {:.3f} and rise/span = {} per span; Chinese CFST arches "
                  "mostly use catenary axes "
                  "with m between 1.1 and 2.0 and rise/span 1/4 to 1/5 (Chen & Wang, Overview of "
                  "CFST arch bridges in "
                  "China, ASCE Pract. Period. Struct. Des. Constr. 14(2), 2009); 1/5 taken, the "
                  "flatter end, because the "
                  "paper's bridge is an urban river crossing with low piers.",
                  p.axis == ArchAxis::kCatenary ? "catenary" : "parabola", p.arch_axis_coefficient,
                  fmt::join(p.rise_to_span, ", ")));
  say(fmt::format(
      "Springings {} m below the deck plane, so the deck crosses each rib at roughly a third of "
      "the "
      "rise (half-through layout of the paper's Fig. 6a); the ribs spring from the piers and the "
      "abutments, hingeless (fixed), as usual for Chinese CFST arches.",
      p.springing_below_deck_m));
  // Depth-to-span ratio of the main span, against the 1/40-1/70 range the sentence cites.
  const double span_over_depth = p.spans_m[main_span] / p.ribs.height_m;
  say(fmt::format(
      "Twin ribs {} m apart; {} CFST rib, tubes {} x {} m, {} steel and {} core, section depth {} "
      "m (about span/{:.0f} for the main span, {} the 1/40-1/70 typical of truss-rib CFST arches "
      "of 100-200 m); bending stiffness Es Is + 0.6 Ec Ic (GB 50923-2013); lacing adds {} kg/m "
      "per rib.",
      B, p.ribs.section == RibSection::kFourTube ? "four-tube truss" : "dumbbell",
      p.ribs.tube_diameter_m, p.ribs.tube_wall_m, p.ribs.steel, p.ribs.concrete, p.ribs.height_m,
      span_over_depth, span_over_depth >= 40.0 && span_over_depth <= 70.0 ? "within" : "outside",
      p.ribs.lacing_mass_kg_m));
  say(fmt::format(
      "Rib bracing: {} steel tubes {} x {} m at every {} stations where the rib is at least {} m "
      "above "
      "the deck (traffic clearance), symmetric about each crown.",
      p.bracing.pattern == BracingPattern::kK ? "transverse braces plus K diagonals" : "transverse",
      p.bracing.tube_diameter_m, p.bracing.tube_wall_m, p.bracing.every_n_stations,
      p.bracing.clearance_m));
  say(fmt::format(
      "Suspenders: axial members of a high-strength parallel-wire bundle with E = {:.3g} Pa; the "
      "paper's "
      "diameter ({} m) is read as the diameter of the equivalent solid steel area (A = pi d^2 / "
      "4), so the Table "
      "3 replacements scale the axial stiffness with d^2; sheath and anchor mass neglected.",
      p.suspenders.modulus_pa, p.suspenders.diameter_m));
  say(
      fmt::format("Cross beams at every suspender (and column), nominal spacing {} m (each span "
                  "rounded to a whole "
                  "number of panels): prestressed concrete {} x {} m, {}; a typical 1990s "
                  "suspended-deck layout "
                  "with 4-6 m panels.",
                  p.cross_beams.spacing_m, p.cross_beams.width_m, p.cross_beams.height_m,
                  p.cross_beams.concrete));
  say(
      fmt::format("Deck slab ({} m, {}) modelled as a grillage of {} longitudinal strips from rib "
                  "to rib plus transverse "
                  "strips at every slab node (Hambly 1991: I = b t^3/12, J = b t^3/6; transverse "
                  "strips massless so the "
                  "slab mass is counted once).",
                  p.deck.thickness_m, p.deck.concrete, p.deck.strip_lines));
  // A deck continuous over the cross beams (fixity 1, the composite variant) is not the
  // weak cast joint the sentence below describes (issue 14: the bullet contradicted itself).
  if (gamma >= 0.995)
    say(
        fmt::format("Deck joints: the deck is continuous over the cross beams (equivalent fixity "
                    "factor {:.2f} in the main span), as a composite deck with continuous "
                    "reinforcement; axial, lateral and torsional continuity kept.",
                    gamma));
  else
    say(fmt::format(
        "Deck joints: the slab panels are laid on the cross beams with concrete only at "
        "the joints, so the strips "
        "cross each cross beam through a {} m joint zone with {} of the slab's vertical "
        "bending stiffness "
        "(equivalent fixity factor {:.2f} in the main span: weak but not zero "
        "continuity, as a cast joint without "
        "continuous top reinforcement); axial, lateral and torsional continuity kept.",
        p.deck.joint_width_m, p.deck.joint_stiffness_ratio, gamma));
  say(fmt::format(
      "Deck meshed with elements of at most {} m inside each panel (at least 3 plus the two joint "
      "elements), so local slab modes between cross beams are represented.",
      p.deck.element_length_m));
  say(fmt::format(
      "Non-structural mass: {} m asphalt at {} kg/m^3 over the slab width and {} kg/m per edge for "
      "railings, kerbs and services.",
      p.deck.pavement_thickness_m, p.deck.pavement_density_kg_m3, p.deck.edge_mass_kg_m));
  {
    // Lane count and width from the lane centres: the width is the spacing of neighbouring
    // centres when they are evenly spaced.
    std::vector<double> ys = p.deck.lane_y_m;
    std::sort(ys.begin(), ys.end());
    std::string lanes = fmt::format("{} lane{}", ys.size(), ys.size() == 1 ? "" : "s");
    if (ys.size() >= 2) {
      const double w = ys[1] - ys[0];
      bool even = w > 0.0;
      for (std::size_t i = 1; i + 1 < ys.size(); ++i)
        even = even && std::abs(ys[i + 1] - ys[i] - w) < 1e-6;
      if (even) lanes = fmt::format("{} lanes of {} m", ys.size(), w);
    }
    say(fmt::format("Carriageway {} m ({}), centred between the ribs; lanes lane-1.. at y = {} m.",
                    p.deck.carriageway_width_m, lanes, fmt::join(p.deck.lane_y_m, ", ")));
  }
  say(fmt::format(
      "Near the springings, where the rib is below the deck, reinforced concrete columns {} x {} m "
      "carry the cross beams; where the rib is within {} m of the deck plane the cross beam is "
      "tied "
      "rigidly to the rib.",
      p.columns.width_m, p.columns.depth_m, p.suspenders.min_length_m));
  say(fmt::format(
      "Piers: one {} x {} m concrete column under each rib, {} m from foundation (fixed) to the "
      "springings, joined by a {} x {} m cap beam; the deck sits on bearings on the pier heads and "
      "the abutments (vertical {:.2g} N/m, lateral {:.2g} N/m, longitudinal {:.2g} N/m each).",
      p.piers.width_m, p.piers.depth_m, p.piers.height_m, p.piers.cap_width_m, p.piers.cap_height_m,
      p.bearings.vertical_n_m, p.bearings.lateral_n_m, p.bearings.longitudinal_n_m));
  if (lb == LongitudinalBeams::kSteel)
    say(
        fmt::format("Scheme 1 (paper Table 3): steel I longitudinal beams {} m deep (flanges {} x "
                    "{} m, web {} m) "
                    "under every slab strip, continuous over the cross beams and sharing the slab "
                    "nodes without "
                    "shear connection (each bends about its own axis).",
                    gp.height_m, gp.flange_width_m, gp.flange_thickness_m, gp.web_thickness_m));
  if (lb == LongitudinalBeams::kComposite)
    say(fmt::format(
        "Scheme 1 (paper Table 3): steel-concrete composite longitudinal beams {} m deep under "
        "every "
        "slab strip, the strip being the effective flange (transformed section, full shear "
        "connection), continuous over the cross beams.",
        gp.height_m));
  {
    // The steel grades actually used (ribs, bracing, and the longitudinal beams if any).
    std::vector<std::string> steels{p.ribs.steel};
    auto add = [&](const std::string& g) {
      if (std::find(steels.begin(), steels.end(), g) == steels.end()) steels.push_back(g);
    };
    add(p.bracing.steel);
    if (lb != LongitudinalBeams::kNone) add(p.longitudinal_beams.steel);
    say(
        fmt::format("Materials: {} steel (GB 50017), concrete grades by GB 50010 moduli; no "
                    "cracking, creep or dead-load geometric stiffness (linear model about the "
                    "unloaded geometry).",
                    fmt::join(steels, ", ")));
  }
}

}  // namespace

double cfst_arch_axis_z(const CfstArchParameters& p, int span, double s) {
  const double L = p.spans_m.at(span);
  const double f = p.rise_to_span.at(span) * L;
  const double xi = (2.0 * s - L) / L;  // -1 at the first springing, 0 at the crown, 1 at the last
  const double z0 = -p.springing_below_deck_m;
  const double mm = p.arch_axis_coefficient;
  if (p.axis == ArchAxis::kParabola || mm - 1.0 < 1e-9) return z0 + f * (1.0 - xi * xi);
  // Catenary arch axis, measured down from the crown: y = f / (m - 1) (cosh(k xi) - 1),
  // k = arccosh(m); the curve of thrust under a dead load growing from g_crown at the
  // crown to m g_crown at the springing (Chinese arch practice; e.g. Shao Xudong (ed.),
  // Bridge Engineering (Qiaoliang Gongcheng), China Communications Press, ch. on arch
  // axis; JTG/T D65-06-2015 cl. 5.2 on CFST arch axes).
  const double k = std::acosh(mm);
  return z0 + f - f / (mm - 1.0) * (std::cosh(k * xi) - 1.0);
}

GeneratedBridge generate_cfst_arch(const CfstArchParameters& p) {
  check_parameters(p);
  return ArchBuilder(p).build();
}

}  // namespace vbi::bridges
