#include "vbi/fem/modal.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <optional>
#include <vector>

#include "dof_map.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/fem/mode_cache.h"
#include "vbi/linsolve/eigen.h"
#include "vbi/linsolve/ldlt_factor.h"
#include "vbi/linsolve/mass_product.h"

namespace vbi::fem {

void ModeRows::own(Eigen::MatrixXd values) {
  auto held = std::make_shared<const Eigen::MatrixXd>(std::move(values));
  const Eigen::MatrixXd& v = *held;
  view(held, v.data(), v.rows(), v.cols(), v.rows());
}

void ModeRows::view(std::shared_ptr<const void> owner, const double* data, Eigen::Index modes,
                    Eigen::Index columns, Eigen::Index stride) {
  if (modes < 0 || columns < 0 || (columns > 1 && stride < modes))
    throw Error(fmt::format("mode rows of {} modes x {} DOFs cannot have a column stride of {}",
                            modes, columns, stride));
  owner_ = std::move(owner);
  data_ = data;
  modes_ = modes;
  columns_ = columns;
  stride_ = std::max<Eigen::Index>(stride, 1);
}

ModeRows ModeRows::leading(Eigen::Index count) const {
  ModeRows r = *this;
  r.modes_ = std::clamp<Eigen::Index>(count, 0, modes_);
  return r;
}

ModeRows ModeRows::compact(Eigen::Index count) const {
  const Eigen::Index k = std::clamp<Eigen::Index>(count, 0, modes_);
  const View all = by_dof();
  ModeRows r;
  r.column.assign(column.size(), -1);
  Eigen::Index kept = 0;
  for (const int c : column) kept += c >= 0 ? 1 : 0;
  Eigen::MatrixXd values(k, kept);
  Eigen::Index next = 0;
  for (std::size_t dof = 0; dof < column.size(); ++dof)
    if (column[dof] >= 0) {
      values.col(next) = all.col(column[dof]).head(k);
      r.column[dof] = static_cast<int>(next++);
    }
  r.own(std::move(values));
  return r;
}

std::vector<int> ModeRows::columns_in_order(int full_dofs, const std::vector<int>& dofs) {
  std::vector<int> column(static_cast<std::size_t>(full_dofs), -1);
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    if (dofs[k] < 0 || dofs[k] >= full_dofs)
      throw Error(
          fmt::format("mode shape row of DOF {} asked for a model of {} DOFs", dofs[k], full_dofs));
    column[static_cast<std::size_t>(dofs[k])] = static_cast<int>(k);
  }
  return column;
}

bool ModeRows::complete() const {
  return !column.empty() && std::all_of(column.begin(), column.end(), [](int c) { return c >= 0; });
}

namespace {

// Shift (rad^2/s^2) just below zero: K - sigma M stays positive definite for
// free-free structures (rigid-body modes at lambda = 0), and it is small next to the
// lowest flexible eigenvalue of any bridge (0.16 Hz would be lambda = 1).
constexpr double kShift = -1.0;

// The solver's version in every cache key, so a change to it invalidates old entries.
constexpr int kSolverVersion = 3;

/// The mode cache's request text: every parameter the solver sees, and its version.
std::string request_text(int solver_version, int nev, double lambda_max) {
  return fmt::format("sliced-lanczos-{} count={} lambda_max={:a} shift={:a}", solver_version, nev,
                     lambda_max, kShift);
}

double lambda_of(double frequency_hz) {
  return frequency_hz > 0.0 ? std::pow(2.0 * std::numbers::pi * frequency_hz, 2) : 0.0;
}

/// The request selected_modes makes first.
ModalRequest request_for(const ModalSelection& selection) {
  ModalRequest request;
  if (selection.modes > 0) {
    request.count = std::max(selection.modes, 10);
  } else {
    // A cap well above any bridge's count below a useful f_max; the Sturm count at the
    // limit decides how many are actually solved for.
    request.count = 2000;
    request.max_frequency_hz = selection.max_frequency_hz;
  }
  return request;
}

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

/// The full-DOF shapes T * shapes, made from the reduced ones on demand, row by row of T
/// (T converted to rows once per modal analysis): each full DOF is a short combination of
/// reduced ones (one entry 1 for a free or master DOF), so a column of the result is a gather
/// written once, in order. Eigen's product of the column-major T zeroes the 225 MB result first and
/// then scatters into it (0.6 s for the arch's 1,387 modes). The sums are the same as Eigen's, term
/// by term in ascending reduced index, from zero, whichever of the three ways they are taken.
class FullShapes {
 public:
  explicit FullShapes(const SparseMatrix& T) : T_(T) {}

  Eigen::Index rows() const { return T_.rows(); }

  /// Column m of T * shapes (rows() values) into y.
  void column(const Eigen::MatrixXd& shapes, Eigen::Index m, double* y) const {
    const double* x = shapes.col(m).data();
    const int* outer = T_.outerIndexPtr();
    const int* inner = T_.innerIndexPtr();
    const double* value = T_.valuePtr();
    for (Eigen::Index i = 0; i < rows(); ++i) {
      double s = 0.0;
      for (int p = outer[i]; p < outer[i + 1]; ++p) s += value[p] * x[inner[p]];
      y[i] = s;
    }
  }

  /// Rows d0 .. d1 - 1 of T * shapes for every mode, DOF-major (block[(d - d0) * modes +
  /// m]). Mode by mode, so the few reduced values a range of DOFs reads share cache lines.
  void rows(const Eigen::MatrixXd& shapes, Eigen::Index d0, Eigen::Index d1, double* block) const {
    const int* outer = T_.outerIndexPtr();
    const int* inner = T_.innerIndexPtr();
    const double* value = T_.valuePtr();
    const Eigen::Index nm = shapes.cols();
    for (Eigen::Index m = 0; m < nm; ++m) {
      const double* x = shapes.col(m).data();
      for (Eigen::Index i = d0; i < d1; ++i) {
        double s = 0.0;
        for (int p = outer[i]; p < outer[i + 1]; ++p) s += value[p] * x[inner[p]];
        block[(i - d0) * nm + m] = s;
      }
    }
  }

  /// T * shapes, full DOFs x modes.
  Eigen::MatrixXd matrix(const Eigen::MatrixXd& shapes) const {
    Eigen::MatrixXd out(rows(), shapes.cols());
    for (Eigen::Index m = 0; m < shapes.cols(); ++m) column(shapes, m, out.col(m).data());
    return out;
  }

 private:
  const Eigen::SparseMatrix<double, Eigen::RowMajor> T_;
};

constexpr const char* kDirectionNames[4] = {"longitudinal", "lateral", "vertical", "torsional"};

/// Everything after the eigensolver: sign convention, full-DOF shapes (when `full`; else
/// the caller makes the rows it needs from the reduced shapes), effective masses, dominant
/// directions, translation bounds. `dominant` receives the direction codes.
ModalResult post_process(const Model& model, const AssembledModel& sys, linsolve::EigenPairs& ep,
                         std::vector<std::int32_t>& dominant, const FullShapes& full_shapes,
                         bool full) {
  const int n = sys.reduced_size();
  const Eigen::Index nm = ep.values.size();
  ModalResult r;
  r.omega = ep.values.cwiseMax(0.0).cwiseSqrt();
  r.frequency_hz = r.omega / (2.0 * std::numbers::pi);
  r.shapes = std::move(ep.vectors);
  // Deterministic sign: the largest component of each mode is positive (the first of equal
  // largest, as Eigen's maxCoeff picks; a plain loop, as Eigen's index visitor is not
  // vectorised: 144 ms for the arch's 1,387 modes before).
  for (Eigen::Index m = 0; m < nm; ++m) {
    const double* col = r.shapes.col(m).data();
    Eigen::Index i = 0;
    double best = -1.0;
    for (Eigen::Index j = 0; j < n; ++j)
      if (std::abs(col[j]) > best) best = std::abs(col[j]), i = j;
    if (n > 0 && col[i] < 0.0) r.shapes.col(m) *= -1.0;
  }
  if (full) r.shapes_full = full_shapes.matrix(r.shapes);
  r.max_translation = Eigen::VectorXd::Zero(nm);
  Eigen::VectorXd column;  // one full column at a time when the full matrix is not made
  if (!full) column.resize(full_shapes.rows());
  for (Eigen::Index m = 0; m < nm; ++m) {
    const double* col = full ? r.shapes_full.col(m).data() : column.data();
    if (!full) full_shapes.column(r.shapes, m, column.data());
    double mx = 0.0;
    for (Eigen::Index node = 0; node + kDofsPerNode <= full_shapes.rows(); node += kDofsPerNode)
      for (int k = 0; k < 3; ++k) mx = std::max(mx, std::abs(col[node + k]));
    r.max_translation[m] = mx;
  }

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
  // Row by row, four modes per pass over M: Eigen's M * block scattered into each column
  // in turn, 45 % of post_process's time (perf).
  constexpr Eigen::Index kBlock = 64;
  Eigen::MatrixXd Mphi;
  dominant.clear();
  // Each direction type's reduced DOFs, once, in ascending order: each type's sum is then
  // its own chain (one running sum per type indexed by the DOF's type waited on the
  // previous DOF's store: half of post_process's time, perf), with the same terms in the
  // same order.
  static constexpr int kType[6] = {0, 1, 2, 3, 2, 1};
  std::vector<int> of_type[4];
  for (int j = 0; j < n; ++j)
    of_type[kType[map.full_of_reduced[static_cast<std::size_t>(j)] % kDofsPerNode]].push_back(j);
  for (Eigen::Index m0 = 0; m0 < nm; m0 += kBlock) {
    const Eigen::Index width = std::min(kBlock, nm - m0);
    linsolve::symmetric_product(sys.M, r.shapes.middleCols(m0, width), Mphi);
    for (Eigen::Index b = 0; b < width; ++b) {
      const Eigen::Index m = m0 + b;
      double e[4] = {0, 0, 0, 0};  // longitudinal, lateral, vertical, torsional
      const double* phi = r.shapes.col(m).data();
      const double* mphi = Mphi.col(b).data();
      for (int t = 0; t < 4; ++t)
        for (const int j : of_type[t]) e[t] += phi[j] * mphi[j];
      const auto code = static_cast<std::int32_t>(std::max_element(e, e + 4) - e);
      dominant.push_back(code);
      r.dominant_direction.emplace_back(kDirectionNames[code]);
    }
  }
  return r;
}

/// `dofs` sorted and unique, as ModeRows keeps them.
std::vector<int> row_dofs(const ShapeSelection& s) {
  std::vector<int> d = s.dofs;
  std::sort(d.begin(), d.end());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  return d;
}

/// The result an entry holds, with the shapes `want` asks for; nothing when a block fails.
std::optional<ModalResult> from_entry(const Model& model, const AssembledModel& sys,
                                      ModeCache::Entry& entry, const ShapeSelection& want) {
  const ModeTable& t = entry.table();
  const int nm = entry.modes();
  ModalResult r;
  r.omega = t.values.cwiseMax(0.0).cwiseSqrt();
  r.frequency_hz = r.omega / (2.0 * std::numbers::pi);
  r.effective_mass = t.effective_mass;
  r.total_mass = t.total_mass;
  r.max_translation = t.max_translation;
  for (const std::int32_t d : t.dominant) r.dominant_direction.emplace_back(kDirectionNames[d]);
  const int full = sys.full_size();
  if (want.matrices) {
    std::vector<int> all(static_cast<std::size_t>(full));
    for (int i = 0; i < full; ++i) all[static_cast<std::size_t>(i)] = i;
    ModeRows every;
    if (!entry.map_rows(all, nm, every)) return std::nullopt;
    r.shapes_full = every.by_dof().transpose();
    every = ModeRows();
    // Each reduced DOF is one full DOF with coefficient 1 in T (a master or a free DOF),
    // so its rows of T * shapes are the reduced shapes exactly.
    const detail::DofMap map = detail::build_dof_map(model);
    r.shapes.resize(sys.reduced_size(), nm);
    for (int j = 0; j < sys.reduced_size(); ++j)
      r.shapes.row(j) = r.shapes_full.row(map.full_of_reduced[static_cast<std::size_t>(j)]);
  } else {
    const std::vector<int> dofs = row_dofs(want);
    if (!entry.map_rows(dofs, nm, r.rows)) return std::nullopt;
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
  const int nev = std::min(req.count, n);
  // All modes below f_max in one sliced solve: the Sturm count at lambda_max says how
  // many there are, so no growing of the request is needed.
  const double lambda_max = lambda_of(req.max_frequency_hz);
  const auto request_of = [&](int solver_version) {
    return request_text(solver_version, nev, lambda_max);
  };
  const std::string request = request_of(kSolverVersion);
  std::string key;
  if (cache) {
    key = ModeCache::key(sys.K, sys.M, request);
    if (auto entry = cache->open(key); entry && entry->reduced_dofs() == n &&
                                       entry->full_dofs() == sys.full_size() &&
                                       entry->modes() <= nev) {
      if (auto hit = from_entry(model, sys, *entry, req.shapes)) {
        log::verbose("modes read from the cache ({})", cache->path_of(key).string());
        return std::move(*hit);
      }
    }
  }
  linsolve::EigenPairs ep;
  bool converted = false;
  if (cache) {
    // An entry of format 1 (raw eigenpairs) converts to the result of the solver that
    // wrote it: format 1 was written only by solver version 1, whose pairs pass the same
    // Sturm checks and agree with today's (version 3) to ~1e-10, so a cache stays warm.
    const std::string old_key = ModeCache::format1_key(sys.K, sys.M, request_of(1));
    if (auto old = cache->load_format1(old_key);
        old && old->vectors.rows() == n && old->values.size() <= nev) {
      log::verbose("modes converted from a format-1 cache entry ({})",
                   cache->path_of(old_key).string());
      ep = {std::move(old->values), std::move(old->vectors)};
      converted = true;
    }
  }
  const auto t_solve = std::chrono::steady_clock::now();
  auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  if (!converted) ep = solve_pairs_uncached(model, sys, nev, lambda_max);
  const double solve_s = seconds_since(t_solve);
  const auto t_after = std::chrono::steady_clock::now();
  const Eigen::VectorXd lambda = ep.values;
  std::vector<std::int32_t> dominant;
  // Numbers only: the full shapes are never held, only made row by row for the cache and
  // for the rows the runs read (a 225 MB matrix per bridge of the arch, written once and
  // read twice, was 2-3 % of a cold modal solve).
  const bool full = req.shapes.matrices;
  const FullShapes full_shapes(sys.T);
  ModalResult r = post_process(model, sys, ep, dominant, full_shapes, full);
  if (cache) {
    const ModeTable table{lambda, r.effective_mass, r.total_mass, r.max_translation, dominant};
    if (full) {
      cache->store(key, table, r.shapes_full, n);
    } else {
      ModeCache::ShapeSource source;
      source.full_dofs = full_shapes.rows();
      source.modes = r.shapes.cols();
      source.rows = [&](Eigen::Index d0, Eigen::Index d1, double* block) {
        full_shapes.rows(r.shapes, d0, d1, block);
      };
      cache->store(key, table, source, n);
    }
  }
  if (!full) {
    const std::vector<int> dofs = row_dofs(req.shapes);
    r.rows.column = ModeRows::columns_in_order(sys.full_size(), dofs);
    const Eigen::Index nm = r.omega.size();
    Eigen::MatrixXd by_dof(nm, static_cast<Eigen::Index>(dofs.size()));
    // Runs of consecutive DOFs at a time (a deck node's six), DOF-major as by_dof is.
    for (std::size_t k = 0; k < dofs.size();) {
      std::size_t e = k + 1;
      while (e < dofs.size() && dofs[e] == dofs[e - 1] + 1 && e - k < 64) ++e;
      full_shapes.rows(r.shapes, dofs[k], dofs[e - 1] + 1,
                       by_dof.col(static_cast<Eigen::Index>(k)).data());
      k = e;
    }
    r.rows.own(std::move(by_dof));
    r.shapes = Eigen::MatrixXd();
  }
  log::verbose("{} modes {} in {:.2f} s, post-processed{} in {:.2f} s", r.omega.size(),
               converted ? "converted" : "solved", solve_s, cache ? " and stored" : "",
               seconds_since(t_after));
  return r;
}

double mode_at(const ModalResult& modes, const DofWeights& weights, int mode) {
  double s = 0.0;
  if (modes.shapes_full.cols() > mode) {
    for (const auto& [dof, w] : weights) s += w * modes.shapes_full(dof, mode);
    return s;
  }
  if (mode >= modes.rows.modes())
    throw Error(fmt::format("the shape of mode {} was not kept", mode + 1));
  for (const auto& [dof, w] : weights) {
    if (!modes.rows.has(dof)) throw Error(fmt::format("mode shapes of DOF {} were not kept", dof));
    s += w * modes.rows.by_dof()(mode, modes.rows.column[static_cast<std::size_t>(dof)]);
  }
  return s;
}

ModalResult selected_modes(const Model& model, const AssembledModel& sys,
                           const ModalSelection& selection, const ModeCache* cache,
                           const ShapeSelection& shapes) {
  ModalRequest request = request_for(selection);
  request.shapes = shapes;
  ModalResult modes = modal_analysis(model, sys, request, cache);
  if (modes.omega.size() < 10 && modes.omega.size() < sys.reduced_size()) {
    ModalRequest ten;
    ten.count = std::min(10, sys.reduced_size());
    ten.shapes = shapes;
    modes = modal_analysis(model, sys, ten, cache);
  }
  return modes;
}

int modes_to_solve(const AssembledModel& sys, const ModalSelection& selection,
                   const ModeCache* cache) {
  const ModalRequest request = request_for(selection);
  const int nev = std::min(request.count, sys.reduced_size());
  const double lambda_max = lambda_of(request.max_frequency_hz);
  // Only whether the entry is there: modal_analysis opens and checks it (and warns once
  // when it is damaged).
  if (cache != nullptr) {
    std::error_code ec;
    const auto key = ModeCache::key(sys.K, sys.M, request_text(kSolverVersion, nev, lambda_max));
    if (std::filesystem::exists(cache->path_of(key), ec)) return 0;
  }
  if (lambda_max <= 0.0) return nev;
  // Sylvester's law of inertia: K - lambda M (M positive definite) has as many negative
  // pivots as the pencil has eigenvalues below lambda.
  Eigen::SparseMatrix<double> A = sys.K - lambda_max * sys.M;
  A.makeCompressed();
  linsolve::CholmodLdlt f;
  for (const double nudge : {0.0, 1e-9, 1e-6}) {
    try {
      if (nudge > 0.0) {
        A = sys.K - lambda_max * (1.0 + nudge) * sys.M;
        A.makeCompressed();
      }
      f.factor(A);
      return std::min(nev, f.negative_pivots());
    } catch (const SolverError&) {
      // Exactly on an eigenvalue (a zero pivot): any nearby limit serves an estimate.
    }
  }
  return nev;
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
  r.max_translation = modes.max_translation.head(k);
  r.rows = modes.rows.leading(k);
  return r;
}

}  // namespace vbi::fem
