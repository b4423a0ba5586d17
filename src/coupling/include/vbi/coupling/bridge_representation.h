#pragma once
// The bridge as the coupled solver sees it: coordinates q (modal amplitudes or
// the reduced FE DOFs), operators on them, and the map from a point on the deck
// to those coordinates. The coupled system never knows which form it has.
//
// Thread safety: once built, a representation is read-only. The step-size
// dependent effective operator is made on first request and memoised under a
// lock, so several runs (threads) may share one bridge.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "vbi/fem/interpolation.h"

namespace vbi::coupling {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;

/// A = M + gamma_dt C + beta_dt2 K of one step size, immutable once made.
class EffectiveOperator {
 public:
  virtual ~EffectiveOperator() = default;
  /// Overwrites the columns of x with A^-1 x. Safe to call from several threads.
  virtual void solve_in_place(Eigen::Ref<Matrix> x) const = 0;
  /// 1 / A_ii when A is diagonal (the modal form), else null: lets the coupled step
  /// fuse the solve into its channel loops.
  virtual const Vector* inverse_diagonal() const { return nullptr; }
  double beta_dt2 = 0, gamma_dt = 0;  ///< s^2, s: the coefficients it was made for
};

/// One DOF's share of a cubic along a deck interval: its weight is c[0] + c[1] s + c[2] s^2 +
/// c[3] s^3.
struct CubicTerm {
  int dof = 0;
  double c[4] = {0, 0, 0, 0};
};

class BridgeRepresentation {
 public:
  virtual ~BridgeRepresentation() = default;
  virtual int size() const = 0;
  /// out = C v + K d (out pre-sized: no allocation).
  virtual void internal_force(const Eigen::Ref<const Vector>& d, const Eigen::Ref<const Vector>& v,
                              Vector& out) const = 0;
  /// The effective operator for these coefficients, made once and shared (thread-safe).
  virtual std::shared_ptr<const EffectiveOperator> effective(double beta_dt2,
                                                             double gamma_dt) const = 0;
  /// Solves M x = y (initial acceleration). Thread-safe.
  virtual Vector solve_mass(const Vector& rhs) const = 0;
  /// The coordinates' generalised weights of a full-DOF weight row (w^T u_full = result^T q).
  Vector project(const fem::DofWeights& weights) const;
  /// out += scale * project(weights), without allocating.
  virtual void add_projection(const fem::DofWeights& weights, double scale,
                              Eigen::Ref<Vector> out) const = 0;
  /// out.col(p) += sum_k terms[k].c[p] project(unit weight on terms[k].dof) for p < 4 (out:
  /// size x 4): the coefficient vectors of a cubic, each DOF's row read once where the form
  /// allows it. Default: add_projection per term and power.
  virtual void add_cubic_projection(const CubicTerm* terms, int count,
                                    Eigen::Ref<Matrix> out) const;
  /// Full nodal displacements (6 per node) from coordinates.
  virtual Vector full_displacement(const Vector& q) const = 0;
  /// The same for several coordinate vectors at once (the columns of qs): for the modal
  /// form one matrix product, several times cheaper per column than full_displacement()
  /// column by column, which reads all the mode shapes each time (the frames of an
  /// animation). A column may differ in its last bits with the number of columns asked
  /// for together: a caller wanting reproducible bytes fixes its batches.
  virtual Matrix full_displacements(const Matrix& qs) const;
  virtual std::string dof_name(int i) const = 0;
  /// Per coordinate, the |q_i| at which some physical translation reaches `physical` (m):
  /// `physical` itself for FE DOFs, `physical` / max |phi| for a mode shape phi.
  virtual Vector coordinate_limits(double physical) const = 0;
  /// Highest natural frequency represented (Hz), for choosing the time step.
  virtual double highest_frequency_hz() const = 0;
};

}  // namespace vbi::coupling
