#include "vbi/fem/modal.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "dof_map.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/fem/mode_cache.h"
#include "vbi/linsolve/eigen.h"

namespace vbi::fem {
namespace {

// Shift (rad^2/s^2) just below zero: K - sigma M stays positive definite for
// free-free structures (rigid-body modes at lambda = 0), and it is small next to the
// lowest flexible eigenvalue of any bridge (0.16 Hz would be lambda = 1).
constexpr double kShift = -1.0;

linsolve::EigenPairs solve_pairs_uncached(const Model& model, const AssembledModel& sys, int nev,
                                          double lambda_max) {
  try {
    if (lambda_max > 0.0) return linsolve::sliced_eigenpairs(sys.K, sys.M, kShift, lambda_max, nev);
    return linsolve::lowest_eigenpairs(sys.K, sys.M, nev, kShift);
  } catch (const SolverError& e) {
    detail::throw_mechanism(
        model, sys, detail::build_dof_map(model), -1,
        fmt::format("modal analysis failed ({}): K - sigma M is singular", e.what()));
  }
}

linsolve::EigenPairs solve_pairs(const Model& model, const AssembledModel& sys, int nev,
                                 double lambda_max, const ModeCache* cache) {
  // Every parameter the solver sees is in the key; the solver's version too, so a
  // change to it invalidates old entries.
  const std::string request =
      fmt::format("sliced-lanczos-2 count={} lambda_max={:a} shift={:a}", nev, lambda_max, kShift);
  std::string key;
  if (cache) {
    key = ModeCache::key(sys.K, sys.M, request);
    if (auto hit = cache->load(key);
        hit && hit->vectors.rows() == sys.reduced_size() && hit->values.size() <= nev) {
      log::verbose("modes read from the cache ({})", cache->path_of(key).string());
      return {std::move(hit->values), std::move(hit->vectors)};
    }
  }
  linsolve::EigenPairs ep = solve_pairs_uncached(model, sys, nev, lambda_max);
  if (cache) cache->store(key, {ep.values, ep.vectors});
  return ep;
}

/// Rigid-body influence vectors on the reduced DOFs for X, Y, Z and rotations about
/// axes through the node centroid (rotations move the translations too).
Eigen::MatrixXd influence(const Model& model, const detail::DofMap& map) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Node& n : model.nodes) c += n.position;
  if (!model.nodes.empty()) c /= static_cast<double>(model.nodes.size());
  const int n = map.reduced_size();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(n, 6);
  for (int j = 0; j < n; ++j) {
    const int full = map.full_of_reduced[static_cast<size_t>(j)];
    const int node = full / kDofsPerNode, k = full % kDofsPerNode;
    const Eigen::Vector3d x = model.nodes[static_cast<size_t>(node)].position - c;
    if (k < 3) {
      r(j, k) = 1.0;
      for (int a = 0; a < 3; ++a) r(j, 3 + a) = Eigen::Vector3d::Unit(a).cross(x)[k];
    } else {
      r(j, k) = 1.0;
    }
  }
  return r;
}

}  // namespace

ModalResult modal_analysis(const Model& model, const AssembledModel& sys, const ModalRequest& req,
                           const ModeCache* cache) {
  if (req.count < 1)
    throw InputError(SourceLocation{}, "modal.count",
                     fmt::format("must be >= 1, got {}", req.count));
  if (!(req.max_frequency_hz >= 0.0))
    throw InputError(SourceLocation{}, "modal.max_frequency_hz", "must be >= 0");
  const int n = sys.reduced_size();
  const int cap = std::min(req.count, n);

  linsolve::EigenPairs ep;
  if (req.max_frequency_hz > 0.0) {
    // All modes below f_max in one sliced solve: the Sturm count at lambda_max says how
    // many there are, so no growing of the request is needed.
    const double lambda_max = std::pow(2.0 * std::numbers::pi * req.max_frequency_hz, 2);
    ep = solve_pairs(model, sys, cap, lambda_max, cache);
  } else {
    ep = solve_pairs(model, sys, cap, 0.0, cache);
  }

  const Eigen::Index nm = ep.values.size();
  ModalResult r;
  r.omega = ep.values.cwiseMax(0.0).cwiseSqrt();
  r.frequency_hz = r.omega / (2.0 * std::numbers::pi);
  r.shapes = std::move(ep.vectors);
  // Deterministic sign: the largest component of each mode is positive.
  for (Eigen::Index m = 0; m < nm; ++m) {
    Eigen::Index i = 0;
    r.shapes.col(m).cwiseAbs().maxCoeff(&i);
    if (r.shapes(i, m) < 0.0) r.shapes.col(m) *= -1.0;
  }
  r.shapes_full = sys.T * r.shapes;

  // Effective modal mass M*_n = Gamma_n^2 with Gamma_n = phi_n^T M r for unit
  // rigid-body motion r and mass-normalised phi (Chopra, Dynamics of Structures,
  // eqs. 13.2.3 and 13.2.11).
  const detail::DofMap map = detail::build_dof_map(model);
  const Eigen::MatrixXd infl = influence(model, map);
  const Eigen::MatrixXd Mr = sys.M * infl;
  const Eigen::MatrixXd gamma = r.shapes.transpose() * Mr;  // modes x 6
  r.effective_mass = gamma.cwiseProduct(gamma);
  for (int d = 0; d < 3; ++d) r.total_mass[d] = infl.col(d).dot(Mr.col(d));

  // Dominant direction: the DOF type holding the largest share of the mode's kinetic
  // energy phi_i (M phi)_i. Bending rotations count with the translation they
  // accompany (ry with vertical, rz with lateral); rx is twist.
  // M phi in blocks of modes: a DOFs x modes product would be one more copy of the shapes.
  constexpr Eigen::Index kBlock = 64;
  Eigen::MatrixXd Mphi;
  for (Eigen::Index m0 = 0; m0 < nm; m0 += kBlock) {
    const Eigen::Index width = std::min(kBlock, nm - m0);
    Mphi.noalias() = sys.M * r.shapes.middleCols(m0, width);
    for (Eigen::Index b = 0; b < width; ++b) {
      const Eigen::Index m = m0 + b;
      double e[4] = {0, 0, 0, 0};  // longitudinal, lateral, vertical, torsional
      for (int j = 0; j < n; ++j) {
        const int k = map.full_of_reduced[static_cast<size_t>(j)] % kDofsPerNode;
        static constexpr int kType[6] = {0, 1, 2, 3, 2, 1};
        e[kType[k]] += r.shapes(j, m) * Mphi(j, b);
      }
      static const char* const kNames[4] = {"longitudinal", "lateral", "vertical", "torsional"};
      r.dominant_direction.emplace_back(kNames[std::max_element(e, e + 4) - e]);
    }
  }
  return r;
}

ModalResult selected_modes(const Model& model, const AssembledModel& sys,
                           const ModalSelection& selection, const ModeCache* cache) {
  ModalRequest request;
  if (selection.modes > 0) {
    request.count = std::max(selection.modes, 10);
  } else {
    // A cap well above any bridge's count below a useful f_max; the Sturm count at the
    // limit decides how many are actually solved for.
    request.count = 2000;
    request.max_frequency_hz = selection.max_frequency_hz;
  }
  ModalResult modes = modal_analysis(model, sys, request, cache);
  if (modes.omega.size() < 10 && modes.omega.size() < sys.reduced_size()) {
    ModalRequest ten;
    ten.count = std::min(10, sys.reduced_size());
    modes = modal_analysis(model, sys, ten, cache);
  }
  return modes;
}

int retained_mode_count(const ModalResult& modes, const ModalSelection& selection) {
  const auto found = static_cast<int>(modes.omega.size());
  if (selection.modes > 0) return std::min(selection.modes, found);
  int used = 0;
  while (used < found && modes.frequency_hz[used] <= selection.max_frequency_hz) ++used;
  if (used == 0)
    throw InputError(
        fmt::format("analysis.max_frequency_hz = {} Hz is below the first mode ({:.3f} Hz)",
                    selection.max_frequency_hz, found > 0 ? modes.frequency_hz[0] : 0.0));
  return used;
}

ModalResult leading_modes(const ModalResult& modes, int count) {
  const int k = std::clamp(count, 0, static_cast<int>(modes.omega.size()));
  ModalResult r;
  r.omega = modes.omega.head(k);
  r.frequency_hz = modes.frequency_hz.head(k);
  r.shapes = modes.shapes.leftCols(k);
  r.shapes_full = modes.shapes_full.leftCols(k);
  r.effective_mass = modes.effective_mass.topRows(k);
  r.total_mass = modes.total_mass;
  r.dominant_direction.assign(modes.dominant_direction.begin(),
                              modes.dominant_direction.begin() + k);
  return r;
}

}  // namespace vbi::fem
