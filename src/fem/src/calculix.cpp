#include "vbi/fem/calculix.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <ostream>
#include <set>
#include <sstream>
#include <tuple>

#include "element.h"
#include "vbi/core/error.h"

// Why the deck looks the way it does (docs/calculix-export.md has the full table).
//
// CalculiX has no Euler-Bernoulli frame element that carries mass: its B31/B32 beams are
// expanded into 3D bricks (C3D8I/C3D20R) whose one-element-wide cross-section brings
// shear deformation, rotary inertia and the brick's own St Venant torsion, and its only
// true beam, the U1 user element (*BEAM SECTION, SECTION=GENERAL), refuses frequency
// steps ("no dynamic or buckling calculation for this type of element", ccx 2.20). So a
// vbi beam (EA, EIy, EIz, GJ, mass, polar inertia) is written as three parallel B32R
// elements on the same three nodes, each carrying one action, with the mass lumped on
// the nodes:
//   V  a rectangle thin across local y (aspect kAspect): EA/2 and the vertical bending;
//   L  a rectangle thin across local z: EA/2 and the lateral bending;
//   T  a thin tube with near-zero axial modulus: the torsion (no warping for a tube);
// V and L get orthotropic materials (*ELASTIC, TYPE=ENGINEERING CONSTANTS, in the
// member's axes through *ORIENTATION) with shear moduli kShearFactor times E, which
// neutralises their shear deformation; their torsion (thin strips) is small and
// subtracted from what T carries. The bricks get a token density (a zero density
// crashes ccx 2.20) and the member mass goes to point masses at the element's nodes
// with Simpson weights 1/6, 4/6, 1/6, so there is no rotary inertia of bending, as in
// vbi. The polar inertia is given by pairs of point masses that follow only the twist
// of their node (linear *EQUATIONs), since a point mass off the axis would also add
// rotary inertia of bending.

namespace vbi::fem {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Thin-to-thick ratio of the V and L rectangles: their unwanted bending about the other
// axis scales with its square, their torsion with its square times kShearFactor.
constexpr double kAspect = 0.0005;
// Shear modulus over Young's modulus of the V and L materials: the shear parameter
// 12 EI / (G A_s L^2) (Przemieniecki 1968, ch. 5) falls by this factor against G = E/2.
constexpr double kShearFactor = 1000.0;
// Shear modulus over E of the shear a strip's own bending does not use.
constexpr double kSoftShear = 1e-5;
// Axial modulus of the torsion circle relative to V's: its bending and axial stiffness
// are then negligible, while its shear modulus carries GJ.
constexpr double kTorsionAxialFraction = 1e-6;
// Wall of the torsion tube over its outer radius.
constexpr double kTubeWall = 0.1;
// Brick mass relative to the member mass (the bricks need a non-zero density).
constexpr double kTokenDensity = 1e-6;
// Length (m) of the arms that carry rotary inertia (longer where the node is light).
constexpr double kArmLength = 0.5;
// Stiff arms are this many times stiffer than the stiffest member (rigid, yet well
// conditioned in double precision).
constexpr double kStiffFactor = 1000.0;

std::string num(double v) { return fmt::format("{:.10e}", v); }

/// One term of a linear constraint: coefficient * u(node, dof), dof 1..6.
struct Term {
  int node;
  int dof;
  double coef;
};

struct SectionSplit {
  double a;           ///< thin-to-thick ratio used
  double bV, hV, EV;  ///< V rectangle: width along local y, height along local z, modulus
  double bL, hL, EL;  ///< L rectangle
  double rT, tT, GT;  ///< T tube outer radius, wall and shear modulus
  double brick_density_V, brick_density_L, brick_density_T;
};

SectionSplit split_section(const Section& s, std::vector<std::string>& notes) {
  // Unwanted bending of each rectangle about its weak axis is kAspect^2 times its strong
  // one; solve the 2 x 2 system so the sums are exact:
  // EIy = EIy_V + a^2 EIz_L, EIz = a^2 EIy_V + EIz_L.
  double a = kAspect;
  const double eiy = std::max(s.EIy, 1e-12 * s.EA), eiz = std::max(s.EIz, 1e-12 * s.EA);
  while (a * a * std::max(eiy / eiz, eiz / eiy) > 0.01) a *= 0.5;
  const double a2 = a * a, det = 1.0 - a2 * a2;
  const double eiy_v = (eiy - a2 * eiz) / det, eiz_l = (eiz - a2 * eiy) / det;
  SectionSplit p{};
  p.a = a;
  const double ea_half = 0.5 * s.EA;
  p.hV = std::sqrt(12.0 * eiy_v / ea_half);
  p.bV = a * p.hV;
  p.EV = ea_half / (p.bV * p.hV);
  p.bL = std::sqrt(12.0 * eiz_l / ea_half);
  p.hL = a * p.bL;
  p.EL = ea_half / (p.bL * p.hL);
  // The strips' own torsion is left out: with kAspect this small it is below 0.1 % of GJ
  // in either regime (free St Venant torsion of a thin strip, Timoshenko & Goodier sec. 109,
  // J = long thin^3 / 3 with G = kShearFactor E; or, with the section held rigid at the
  // knots, the soft shear kSoftShear E times the strong moment of inertia), and measured
  // torsion frequencies agree best without subtracting it (docs/calculix-export.md).
  const double gj_t = std::max(s.GJ, 1e-12 * s.EA);
  if (s.GJ <= 0.0)
    notes.push_back(
        fmt::format("section '{}' has GJ = 0; exported with a token torsion stiffness", s.name));
  // A thin tube: CalculiX's PIPE section integrates the wall exactly (checked against
  // J = pi/2 (ro^4 - ri^4) to 1e-5), whereas its solid CIRC brick comes out 2.4 % soft.
  p.rT = 0.25 * std::min(p.hV, p.bL);
  p.tT = kTubeWall * p.rT;
  const double ri = p.rT - p.tT;
  const double jt = 0.5 * std::numbers::pi * (std::pow(p.rT, 4) - std::pow(ri, 4));
  p.GT = gj_t / jt;
  const double m = std::max(s.mass_per_length, 1.0);
  p.brick_density_V = kTokenDensity * m / (p.bV * p.hV);
  p.brick_density_L = kTokenDensity * m / (p.bL * p.hL);
  p.brick_density_T = kTokenDensity * m / (std::numbers::pi * (p.rT * p.rT - ri * ri));
  return p;
}

class DeckWriter {
 public:
  DeckWriter(const Model& model, const CalculixOptions& options)
      : m_(model), opt_(options), next_node_(static_cast<int>(model.nodes.size()) + 1) {
    for (const auto& n : model.nodes) pos_.push_back(n.position);
    mass_.assign(pos_.size(), 0.0);
    rot_.assign(pos_.size(), Matrix3d::Zero());
    alias_.resize(pos_.size());
    for (std::size_t n = 0; n < pos_.size(); ++n) alias_[n] = static_cast<int>(n) + 1;
    for (const Support& sp : model.supports)
      for (int k = 0; k < 6; ++k)
        if (sp.fixed & (1u << k)) fixed_.insert({sp.node + 1, k + 1});
    reference_stiffness();
  }

  CalculixDeck write(std::ostream& out) {
    check_supported();
    collect_links();
    collect_beams();
    collect_masses();
    add_twist_arms();
    relocate_supported_masses();
    emit(out);
    result_.nodes = static_cast<int>(pos_.size());
    return result_;
  }

 private:
  struct BeamGroup {
    int section;
    Vector3d x, y;
    std::vector<std::array<int, 3>> elements;  // CalculiX nodes i, mid, j
  };
  /// A stiff, massless B32R standing in for a rigid arm (links, offsets, twist arms).
  struct StiffElement {
    std::array<int, 3> nodes;
    Vector3d n1;  // a direction normal to the element
    double side;  // m, the element length until emit() turns it into the square side
  };

  [[noreturn]] static void unsupported(const std::string& what) {
    throw InputError("CalculiX export: " + what + " (docs/calculix-export.md)");
  }

  // CalculiX ignores the rotational DOFs of beam nodes in *EQUATION (checked with ccx
  // 2.20: a twist-coupled mass does not change any frequency), so everything that needs
  // rotations in a constraint is refused or built from stiff elements instead.
  void check_supported() {
    for (const Beam& b : m_.beams)
      if (b.release_i || b.release_j)
        unsupported("moment releases need rotational DOFs in *EQUATION, which CalculiX ignores");
    for (const Spring& s : m_.springs)
      for (int k = 3; k < 6; ++k)
        if (s.stiffness[static_cast<std::size_t>(k)] > 0.0)
          unsupported(
              "rotational springs are not exported (CalculiX beam nodes have no "
              "rotational DOF of their own for SPRING1/SPRING2)");
    for (const RigidLink& l : m_.rigid_links)
      if (l.dofs != kAllDofs)
        unsupported("a rigid link on some DOFs only needs rotations in *EQUATION");
  }

  /// Largest translational and rotational member stiffness, for sizing the stiff arms.
  void reference_stiffness() {
    for (const Beam& b : m_.beams) {
      const Section& s = m_.sections[static_cast<std::size_t>(b.section)];
      const double L = detail::beam_frame(m_, b).length;
      k_trans_ =
          std::max({k_trans_, s.EA / L, 12.0 * s.EIy / (L * L * L), 12.0 * s.EIz / (L * L * L)});
      k_rot_ = std::max({k_rot_, 4.0 * s.EIy / L, 4.0 * s.EIz / L, s.GJ / L});
    }
    for (const Truss& t : m_.trusses) {
      const double L =
          (pos_[static_cast<std::size_t>(t.node_j)] - pos_[static_cast<std::size_t>(t.node_i)])
              .norm();
      k_trans_ = std::max(k_trans_, m_.sections[static_cast<std::size_t>(t.section)].EA / L);
    }
  }

  int new_node(const Vector3d& x) {
    pos_.push_back(x);
    mass_.push_back(0.0);
    rot_.push_back(Matrix3d::Zero());
    alias_.push_back(next_node_);
    return next_node_++;
  }
  int idx(int ccx_node) const { return ccx_node - 1; }
  /// CalculiX node of vbi node n (a coincident rigid-link slave is merged into its master).
  int ccx(int vbi_node) const { return alias_[static_cast<std::size_t>(vbi_node)]; }

  Vector3d normal_to(const Vector3d& a) const {
    Eigen::Index least;
    a.cwiseAbs().minCoeff(&least);
    return a.cross(Vector3d::Unit(least)).normalized();
  }

  void stiff_element(int a, int b) {
    const Vector3d xa = pos_[idx(a)], xb = pos_[idx(b)];
    const double d = (xb - xa).norm();
    const int mid = new_node(0.5 * (xa + xb));
    stiff_.push_back({{a, mid, b}, normal_to((xb - xa) / d), d});
  }

  /// Translational linear constraint; the first term's node is the slave, whose term
  /// with DOF `dependent` (or its largest) CalculiX eliminates.
  void equation(std::vector<Term> t, int dependent = 0) {
    std::vector<Term> kept;
    double big = 0.0;
    for (const Term& x : t) big = std::max(big, std::abs(x.coef));
    // Terms on supported DOFs are zero; CalculiX rejects them ("add_bo_st: coefficient
    // should be 0").
    for (const Term& x : t)
      if (std::abs(x.coef) > 1e-12 * big && !fixed_.count({x.node, x.dof})) kept.push_back(x);
    const int slave = t.front().node;
    auto first = std::max_element(kept.begin(), kept.end(), [&](const Term& p, const Term& q) {
      auto rank = [&](const Term& x) {
        if (x.node != slave) return -1.0;
        return dependent > 0 ? (x.dof == dependent ? 1.0 : 0.0) : std::abs(x.coef);
      };
      return rank(p) < rank(q);
    });
    if (first == kept.end() || first->node != slave) return;  // the slave DOF is held
    std::iter_swap(kept.begin(), first);
    if (kept.size() == 1) {  // everything it follows is held: it is held too
      extra_fixed_.push_back({kept.front().node, kept.front().dof});
      fixed_.insert({kept.front().node, kept.front().dof});
      return;
    }
    assert(!dependent_.count({kept.front().node, kept.front().dof}));
    dependent_.insert({kept.front().node, kept.front().dof});
    equations_.push_back(std::move(kept));
  }

  /// Rigid links: a coincident slave becomes the master's node; otherwise a stiff element
  /// joins them (CalculiX ties the element ends to both nodes in all six DOFs).
  void collect_links() {
    bool penalty = false;
    for (const RigidLink& l : m_.rigid_links) {
      const double d =
          (pos_[static_cast<std::size_t>(l.slave)] - pos_[static_cast<std::size_t>(l.master)])
              .norm();
      if (d < 1e-9) {
        alias_[static_cast<std::size_t>(l.slave)] = ccx(l.master);
      } else {
        stiff_element(ccx(l.master), ccx(l.slave));
        penalty = true;
      }
    }
    if (penalty)
      note(
          "rigid links between distinct points are stiff massless B32R elements (about 1000 "
          "times the stiffest member), not exact constraints");
  }

  void collect_beams() {
    std::map<std::string, int> group_of;
    bool offsets = false;
    for (const Beam& b : m_.beams) {
      const detail::BeamFrame f = detail::beam_frame(m_, b);
      const Section& s = m_.sections[static_cast<std::size_t>(b.section)];
      // Rigid end offsets: the bricks start at a node of their own, joined to the vbi node
      // by a stiff element (vbi's rigid-arm transformation).
      auto end_node = [&](int node, const Vector3d& offset) {
        if (offset.norm() < 1e-9) return ccx(node);
        offsets = true;
        const int n = new_node(pos_[static_cast<std::size_t>(node)] + offset);
        stiff_element(ccx(node), n);
        return n;
      };
      const int ni = end_node(b.node_i, b.offset_i), nj = end_node(b.node_j, b.offset_j);
      if (b.shear_deformation && (s.GAy > 0.0 || s.GAz > 0.0))
        note(
            "shear deformation of Timoshenko members is not exported: the bricks are made "
            "rigid in shear (vbi's Euler-Bernoulli limit)");
      const int mid = new_node(0.5 * (f.end_i + f.end_j));
      const Vector3d x = f.R.row(0).transpose(), y = f.R.row(1).transpose();
      const std::string key = fmt::format("{}|{:.7f},{:.7f},{:.7f}|{:.7f},{:.7f},{:.7f}", b.section,
                                          x[0], x[1], x[2], y[0], y[1], y[2]);
      auto [it, fresh] = group_of.emplace(key, static_cast<int>(groups_.size()));
      if (fresh) groups_.push_back({b.section, x, y, {}});
      groups_[static_cast<std::size_t>(it->second)].elements.push_back({ni, mid, nj});
      // Translational mass with Simpson weights 1/6, 4/6, 1/6 on the quadratic element's
      // nodes; the polar inertia half to each end (vbi's twist is linear along the member).
      const double ml = s.mass_per_length * f.length, jl = s.polar_inertia_per_length * f.length;
      const Matrix3d xx = x * x.transpose();
      mass_[idx(ni)] += ml / 6.0;
      mass_[idx(mid)] += 4.0 * ml / 6.0;
      mass_[idx(nj)] += ml / 6.0;
      rot_[idx(ni)] += 0.5 * jl * xx;
      rot_[idx(nj)] += 0.5 * jl * xx;
    }
    if (offsets)
      note("rigid end offsets are stiff massless B32R elements from the node to the member end");
  }

  void collect_masses() {
    bool trusses = false;
    for (const Truss& t : m_.trusses) {
      const int i = ccx(t.node_i), j = ccx(t.node_j);
      const double ml = m_.sections[static_cast<std::size_t>(t.section)].mass_per_length *
                        (pos_[idx(j)] - pos_[idx(i)]).norm();
      mass_[idx(i)] += 0.5 * ml;
      mass_[idx(j)] += 0.5 * ml;
      trusses = trusses || ml > 0.0;
    }
    if (trusses)
      note("truss mass is lumped half on each end (vbi: consistent, m L / 6 [2 1; 1 2])");
    for (const PointMass& p : m_.masses) {
      mass_[idx(ccx(p.node))] += p.mass;
      rot_[idx(ccx(p.node))] += p.rotary_inertia.asDiagonal().toDenseMatrix();
    }
  }

  /// Rotary inertia J of a node, per principal axis a: a stiff arm along p (normal to a)
  /// on each side, and at each arm tip a point mass that follows the tip only along
  /// q = a x p and the node along a and p (translational equations), so it moves with the
  /// twist about a and with no other rotation: 2 m_p d^2 about a, nothing about the
  /// other axes, as vbi's polar inertia. A mass fixed to the arm would also add rotary
  /// inertia of bending.
  void add_twist_arms() {
    const std::size_t n0 = pos_.size();
    for (std::size_t n = 0; n < n0; ++n) {
      const Matrix3d& J = rot_[n];
      if (J.isZero(0.0)) continue;
      const int node = static_cast<int>(n) + 1;
      Eigen::SelfAdjointEigenSolver<Matrix3d> es(J);
      const double scale = es.eigenvalues().cwiseAbs().maxCoeff();
      for (int k = 0; k < 3; ++k) {
        const double lambda = es.eigenvalues()[k];
        if (lambda <= 1e-9 * scale) continue;
        const Vector3d a = es.eigenvectors().col(k).normalized();
        // A twist held by the supports needs no inertia.
        bool held = true;
        for (int j = 0; j < 3; ++j)
          if (std::abs(a[j]) > 1e-9 && !fixed_.count({node, j + 4})) held = false;
        if (held) continue;
        const Vector3d p = normal_to(a), q = a.cross(p);
        // At most a quarter of the node's mass moves to the pair; the arm gets longer.
        double d = kArmLength;
        double mp = lambda / (2.0 * d * d);
        if (mass_[n] > 0.0 && 2.0 * mp > 0.25 * mass_[n]) {
          mp = 0.125 * mass_[n];
          d = std::sqrt(lambda / (2.0 * mp));
        }
        if (2.0 * mp <= mass_[n])
          mass_[n] -= 2.0 * mp;
        else
          note(
              "a node with rotary inertia but too little translational mass: the inertia "
              "pair adds mass");
        for (double sign : {1.0, -1.0}) {
          const int tip = new_node(pos_[n] + sign * d * p);
          stiff_element(node, tip);
          const int pm = new_node(pos_[n] + sign * d * p);
          mass_[idx(pm)] += mp;
          const std::array<std::pair<Vector3d, int>, 3> rows = {
              std::pair{q, tip}, std::pair{a, node}, std::pair{p, node}};
          // Each row eliminates a different DOF of the mass node: the permutation with
          // the largest product of |coefficients| (q, a, p are orthonormal).
          std::array<int, 3> perm = {0, 1, 2}, best = perm;
          double best_score = -1.0;
          do {
            const double sc =
                std::abs(rows[0].first[perm[0]] * rows[1].first[perm[1]] * rows[2].first[perm[2]]);
            if (sc > best_score) {
              best_score = sc;
              best = perm;
            }
          } while (std::next_permutation(perm.begin(), perm.end()));
          for (int r = 0; r < 3; ++r) {
            const auto& [v, src] = rows[static_cast<std::size_t>(r)];
            std::vector<Term> t;
            for (int c = 0; c < 3; ++c) t.push_back({pm, c + 1, v[c]});
            for (int c = 0; c < 3; ++c) t.push_back({src, c + 1, -v[c]});
            equation(std::move(t), best[static_cast<std::size_t>(r)] + 1);
          }
        }
      }
    }
  }

  /// CalculiX turns a support on a beam node into constraints that make the node
  /// dependent, and then rejects a mass on it ("add_bo_st: coefficient should be 0"). Such
  /// a mass moves to a node of its own that follows the free translations; in a held
  /// direction it is held too.
  void relocate_supported_masses() {
    const std::size_t n0 = pos_.size();
    mass_node_.resize(n0);
    for (std::size_t n = 0; n < n0; ++n) {
      const int node = static_cast<int>(n) + 1;
      mass_node_[n] = node;
      bool any = false, all = true;
      for (int k = 1; k <= 3; ++k) {
        const bool f = fixed_.count({node, k}) > 0;
        any = any || f;
        all = all && f;
      }
      if (!any || mass_[n] <= 0.0) continue;
      if (all) {
        mass_[n] = 0.0;  // it can never move
        continue;
      }
      const int mn = new_node(pos_[n]);
      mass_node_.push_back(mn);
      mass_node_[n] = mn;
      for (int k = 1; k <= 3; ++k) {
        if (fixed_.count({node, k})) {
          extra_fixed_.push_back({mn, k});
          fixed_.insert({mn, k});
        } else {
          equation({{mn, k, 1.0}, {node, k, -1.0}});
        }
      }
    }
  }

  void note(std::string s) {
    if (std::find(result_.notes.begin(), result_.notes.end(), s) == result_.notes.end())
      result_.notes.push_back(std::move(s));
  }

  void emit(std::ostream& out) {
    fmt::print(out,
               "** Written by vbi export (docs/calculix-export.md). Units: SI (m, kg, s, N).\n");
    fmt::print(out, "*HEADING\n{}\n", opt_.heading.empty() ? "vbi model" : opt_.heading);
    fmt::print(out, "*NODE, NSET=NALL\n");
    for (std::size_t n = 0; n < pos_.size(); ++n)
      fmt::print(out, "{}, {}, {}, {}\n", n + 1, num(pos_[n].x()), num(pos_[n].y()),
                 num(pos_[n].z()));

    int el = 0;
    std::vector<SectionSplit> split;
    for (const Section& s : m_.sections) split.push_back(split_section(s, result_.notes));
    // Beams: three B32R per vbi beam, one element set per group and role.
    for (std::size_t g = 0; g < groups_.size(); ++g)
      for (const char* role : {"V", "L", "T"}) {
        fmt::print(out, "*ELEMENT, TYPE=B32R, ELSET=B{}{}\n", g, role);
        for (const auto& e : groups_[g].elements)
          fmt::print(out, "{}, {}, {}, {}\n", ++el, e[0], e[1], e[2]);
      }
    for (std::size_t k = 0; k < stiff_.size(); ++k) {
      const auto& e = stiff_[k].nodes;
      fmt::print(out, "*ELEMENT, TYPE=B32R, ELSET=R{}\n{}, {}, {}, {}\n", k, ++el, e[0], e[1],
                 e[2]);
    }
    // Trusses: SPRINGA (axial spring EA / L along the member) with the member mass lumped
    // on its ends. CalculiX's T3D2 is expanded into a brick that bends, which gives every
    // suspender local bending modes that vbi's two-node truss does not have.
    std::map<std::string, std::vector<std::pair<int, int>>> trusses;
    for (const Truss& t : m_.trusses) {
      const int i = ccx(t.node_i), j = ccx(t.node_j);
      const double L = (pos_[idx(j)] - pos_[idx(i)]).norm();
      trusses[num(m_.sections[static_cast<std::size_t>(t.section)].EA / L)].push_back({i, j});
    }
    int truss_set = 0;
    std::vector<std::pair<std::string, std::string>> truss_cards;
    for (const auto& [k, list] : trusses) {
      const std::string set = fmt::format("A{}", truss_set++);
      fmt::print(out, "*ELEMENT, TYPE=SPRINGA, ELSET={}\n", set);
      for (const auto& [i, j] : list) fmt::print(out, "{}, {}, {}\n", ++el, i, j);
      truss_cards.push_back({set, k});
    }
    // Springs: SPRING1 (to ground) or SPRING2 (node to node) per DOF, one set per value
    // (each *SPRING card is a CalculiX material).
    std::map<std::tuple<int, int, std::string>, std::vector<std::pair<int, int>>> springs;
    for (const Spring& s : m_.springs)
      for (int k = 0; k < 3; ++k)
        if (s.stiffness[static_cast<std::size_t>(k)] > 0.0)
          springs[{s.node_j < 0 ? 1 : 2, k + 1, num(s.stiffness[static_cast<std::size_t>(k)])}]
              .push_back({ccx(s.node_i), s.node_j < 0 ? 0 : ccx(s.node_j)});
    int spring_set = 0;
    std::vector<std::pair<std::string, std::string>> spring_cards;
    for (const auto& [key, list] : springs) {
      const auto& [kind, dof, k] = key;
      const std::string set = fmt::format("K{}", spring_set++);
      fmt::print(out, "*ELEMENT, TYPE=SPRING{}, ELSET={}\n", kind, set);
      for (const auto& [i, j] : list) {
        if (kind == 1)
          fmt::print(out, "{}, {}\n", ++el, i);
        else
          fmt::print(out, "{}, {}, {}\n", ++el, i, j);
      }
      spring_cards.push_back({set, kind == 1 ? fmt::format("{}\n{}\n", dof, k)
                                             : fmt::format("{}, {}\n{}\n", dof, dof, k)});
    }
    // Point masses, one set per distinct value (each *MASS card is a CalculiX material).
    std::map<std::string, std::vector<int>> masses;
    for (std::size_t n = 0; n < pos_.size(); ++n)
      if (mass_[n] > 0.0) masses[num(mass_[n])].push_back(mass_node_[n]);
    int mass_set = 0;
    std::vector<std::pair<std::string, std::string>> mass_cards;
    for (const auto& [value, list] : masses) {
      const std::string set = fmt::format("M{}", mass_set++);
      fmt::print(out, "*ELEMENT, TYPE=MASS, ELSET={}\n", set);
      for (int n : list) fmt::print(out, "{}, {}\n", ++el, n);
      mass_cards.push_back({set, value});
    }
    result_.elements = el;

    // Materials and sections of the beams: orthotropic in the member axes.
    for (std::size_t i = 0; i < m_.sections.size(); ++i) {
      const SectionSplit& p = split[i];
      // Engineering constants E1 E2 E3 nu12 nu13 nu23 G12 G13 G23, axis 1 along the member,
      // 2 along local y, 3 along local z; nu = 0 keeps the bricks' bending that of a beam.
      auto ortho = [&](const std::string& name, double e1, double e23, double g12, double g13,
                       double g23, double rho) {
        fmt::print(out,
                   "*MATERIAL, NAME={}\n*ELASTIC, TYPE=ENGINEERING CONSTANTS\n"
                   "{}, {}, {}, 0., 0., 0., {}, {}\n{}\n*DENSITY\n{}\n",
                   name, num(e1), num(e23), num(e23), num(g12), num(g13), num(g23), num(rho));
      };
      // V: stiff in the x-z shear of its vertical bending; soft in x-y shear, which is what
      // its twist works against where CalculiX holds the section rigid at the nodes (the
      // knots), and which its negligible lateral bending does not need. L the other way.
      // In-plane moduli (E2, E3, G23) only keep the thin section from distorting: scaled by
      // kAspect so the stiffness across the thin side stays of the member's order.
      ortho(fmt::format("S{}V", i), p.EV, p.a * p.EV, kSoftShear * p.EV, kShearFactor * p.EV,
            p.a * p.EV, p.brick_density_V);
      ortho(fmt::format("S{}L", i), p.EL, p.a * p.EL, kShearFactor * p.EL, kSoftShear * p.EL,
            p.a * p.EL, p.brick_density_L);
      // The tube is stiff in its own plane (E2, E3) so its cross-section cannot distort.
      ortho(fmt::format("S{}T", i), kTorsionAxialFraction * p.EV, p.GT, p.GT, p.GT, p.GT,
            p.brick_density_T);
    }
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      const BeamGroup& bg = groups_[g];
      const SectionSplit& p = split[static_cast<std::size_t>(bg.section)];
      // Material axes 1 = member axis, 2 = local y (a point on x, a point in the x-y plane).
      fmt::print(out, "*ORIENTATION, NAME=O{}, SYSTEM=RECTANGULAR\n{}, {}, {}, {}, {}, {}\n", g,
                 num(bg.x[0]), num(bg.x[1]), num(bg.x[2]), num(bg.y[0]), num(bg.y[1]),
                 num(bg.y[2]));
      // The section's 1-direction is vbi's local y, so the first dimension is the width.
      const std::string n1 = fmt::format("{}, {}, {}", num(bg.y[0]), num(bg.y[1]), num(bg.y[2]));
      fmt::print(out,
                 "*BEAM SECTION, ELSET=B{0}V, MATERIAL=S{1}V, SECTION=RECT, ORIENTATION=O{0}\n"
                 "{2}, {3}\n{4}\n",
                 g, bg.section, num(p.bV), num(p.hV), n1);
      fmt::print(out,
                 "*BEAM SECTION, ELSET=B{0}L, MATERIAL=S{1}L, SECTION=RECT, ORIENTATION=O{0}\n"
                 "{2}, {3}\n{4}\n",
                 g, bg.section, num(p.bL), num(p.hL), n1);
      fmt::print(out,
                 "*BEAM SECTION, ELSET=B{0}T, MATERIAL=S{1}T, SECTION=PIPE, ORIENTATION=O{0}\n"
                 "{2}, {3}\n{4}\n",
                 g, bg.section, num(p.rT), num(p.tT), n1);
    }
    if (!stiff_.empty()) {
      // One modulus for all stiff arms, E = kStiffFactor k_trans (Pa for N/m per metre);
      // each arm's square side s then gives it at least kStiffFactor times the stiffest
      // member's axial (E s^2 / d), transverse (E s^4 / d^3) and rotational (E s^4 / 3d)
      // stiffness, so long arms are not needlessly stiffer (conditioning).
      const double e_rigid = kStiffFactor * k_trans_;
      for (StiffElement& st : stiff_) {
        const double d = st.side;
        st.side = std::max({std::sqrt(d), std::pow(d * d * d, 0.25),
                            std::pow(3.0 * (k_rot_ / k_trans_) * d, 0.25)});
      }
      fmt::print(out, "*MATERIAL, NAME=RIGID\n*ELASTIC\n{}, 0.\n*DENSITY\n{}\n", num(e_rigid),
                 num(kTokenDensity));
      for (std::size_t k = 0; k < stiff_.size(); ++k) {
        const StiffElement& s = stiff_[k];
        fmt::print(out,
                   "*BEAM SECTION, ELSET=R{}, MATERIAL=RIGID, SECTION=RECT\n{}, {}\n{}, {}, {}\n",
                   k, num(s.side), num(s.side), num(s.n1[0]), num(s.n1[1]), num(s.n1[2]));
      }
    }
    for (const auto& [set, k] : truss_cards) fmt::print(out, "*SPRING, ELSET={}\n\n{}\n", set, k);
    for (const auto& [set, card] : spring_cards)
      fmt::print(out, "*SPRING, ELSET={}\n{}", set, card);
    for (const auto& [set, value] : mass_cards)
      fmt::print(out, "*MASS, ELSET={}\n{}\n", set, value);

    for (const auto& eq : equations_) {
      fmt::print(out, "*EQUATION\n{}\n", eq.size());
      for (std::size_t k = 0; k < eq.size(); ++k)
        fmt::print(out, "{}, {}, {}{}", eq[k].node, eq[k].dof, num(eq[k].coef),
                   (k % 4 == 3 || k + 1 == eq.size()) ? "\n" : ", ");
    }
    if (!m_.supports.empty() || !extra_fixed_.empty()) {
      fmt::print(out, "*BOUNDARY\n");
      for (const Support& s : m_.supports)
        for (int k = 0; k < 6; ++k)
          if (s.fixed & (1u << k)) fmt::print(out, "{}, {}, {}\n", ccx(s.node), k + 1, k + 1);
      for (const auto& [n, k] : extra_fixed_) fmt::print(out, "{}, {}, {}\n", n, k, k);
    }
    fmt::print(out, "*STEP\n*FREQUENCY\n{}\n*END STEP\n", opt_.modes);
  }

  const Model& m_;
  const CalculixOptions& opt_;
  int next_node_;
  std::vector<Vector3d> pos_;
  std::vector<double> mass_;
  std::vector<Matrix3d> rot_;
  std::vector<int> alias_;  // CalculiX node of each node (merged coincident links)
  std::vector<BeamGroup> groups_;
  std::vector<StiffElement> stiff_;
  std::vector<std::vector<Term>> equations_;
  std::set<std::pair<int, int>> dependent_;
  std::set<std::pair<int, int>> fixed_;  // (CalculiX node, DOF 1..6) held by a support
  std::vector<std::pair<int, int>> extra_fixed_;
  std::vector<int> mass_node_;  // CalculiX node carrying each node's lumped mass
  double k_trans_ = 0.0, k_rot_ = 0.0;
  CalculixDeck result_;
};

}  // namespace

CalculixDeck write_calculix_deck(std::ostream& out, const Model& model,
                                 const CalculixOptions& options) {
  validate(model);
  if (options.modes < 1) throw InputError("CalculiX export: modes must be >= 1");
  DeckWriter w(model, options);
  return w.write(out);
}

std::vector<double> read_calculix_frequencies(const std::filesystem::path& dat_file) {
  std::ifstream in(dat_file);
  if (!in) throw Error(fmt::format("cannot read {}", dat_file.string()));
  // The table: a line "E I G E N V A L U E   O U T P U T", a header, then rows
  // "mode eigenvalue omega(rad/time) f(cycles/time) imaginary".
  std::string line;
  std::vector<double> f;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.find("E I G E N V A L U E   O U T P U T") != std::string::npos) {
      in_table = true;
      f.clear();
      continue;
    }
    if (!in_table) continue;
    std::istringstream row(line);
    int mode = 0;
    double ev = 0, omega = 0, hz = 0;
    if (row >> mode >> ev >> omega >> hz) {
      f.push_back(hz);
    } else if (!f.empty()) {
      in_table = false;  // the table has ended; a later step may start another
    }
  }
  if (f.empty()) throw Error(fmt::format("{} holds no eigenvalue table", dat_file.string()));
  return f;
}

}  // namespace vbi::fem
