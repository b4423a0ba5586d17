#pragma once
// The coupled vehicle-bridge system (paper Eq. 29) as a SecondOrderSystem.
// State = [bridge coordinates; vehicle 0 DOFs; vehicle 1 DOFs; ...].
//
// The tyres are contact channels (TyreChannels: geometry, road, active set, loss
// log); this class is the coupled eliminator. The tyre force of a channel is
// P = W + k delta + c delta' (W: static load). Contact is unilateral: a tyre
// whose force would pull leaves the road and carries nothing until it touches
// again. Per step the new accelerations are found by block elimination: one
// multi-right-hand-side bridge solve for the load-free part and the channels'
// influence (Y = A_b^-1 U), the vehicle side's A_v^-1 B and B^T A_v^-1 B made once
// per step size, then a small dense system for the channel forces; the active set
// is iterated until consistent. Nothing is allocated inside the time loop: the work
// arrays are members sized once.
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "vbi/coupling/bridge_representation.h"
#include "vbi/coupling/tyre_channels.h"
#include "vbi/fem/deck.h"
#include "vbi/integration/newmark.h"
#include "vbi/road/profile.h"
#include "vbi/vehicle/vehicle.h"

namespace vbi::coupling {

class ModalBridge;

class VbiSystem : public integration::SecondOrderSystem {
 public:
  /// `road` may be null for a smooth road. The model, deck and bridge must outlive the
  /// system; the bridge is only read, so several systems (threads) may share it.
  VbiSystem(const fem::Model& model, const fem::Deck& deck, const BridgeRepresentation& bridge,
            std::vector<VehicleInstance> vehicles, std::shared_ptr<const road::Profile> road);
  VbiSystem(const VbiSystem&) = delete;
  VbiSystem& operator=(const VbiSystem&) = delete;

  int size() const override { return bridge_size_ + vehicle_dofs_; }
  void initial_acceleration(double t0, const Vector& d0, const Vector& v0, Vector& a0) override;
  void solve_acceleration(double t, const integration::StepCoefficients& c, const Vector& d_pred,
                          const Vector& v_pred, Vector& a) override;
  void accept_step(double t, const Vector& d, const Vector& v, const Vector& a) override;
  std::string dof_name(int i) const override;
  /// 100 m of physical displacement, per coordinate (modal amplitudes scaled by their
  /// largest translation), 100 m or rad for vehicle DOFs.
  Vector displacement_limits() const override;
  static constexpr double kRunawayDisplacement = 100.0;  ///< m

  int bridge_size() const { return bridge_size_; }
  /// Index of vehicle k's first DOF in the state vector.
  int vehicle_offset(std::size_t k) const { return vehicle_offset_[k]; }
  const std::vector<VehicleInstance>& vehicles() const { return vehicles_; }
  /// Vehicle DOFs in static equilibrium on the road profile at t (bridge undeformed).
  Vector equilibrium_state(double t) const;
  const std::vector<ContactLoss>& contact_losses() const { return channels_.losses(); }
  const std::vector<std::vector<TyreState>>& tyre_states() const { return channels_.tyre_states(); }
  const TyreChannels& channels() const { return channels_; }
  /// Largest vehicle natural frequency (Hz) including tyre stiffness on a rigid road.
  double highest_vehicle_frequency_hz() const;
  /// Number of active-set iterations that did not settle (should stay 0).
  long unsettled_steps() const { return unsettled_steps_; }
  /// The tyre damper's rate is the full time derivative of the deck height under the moving
  /// tyre, d/dt w(x(t), t) = w_t + x' w_x: the convective part x' w_x (deck slope times the
  /// contact point's speed) is physics and ON by default (issue 12 item 2; checked against
  /// the modal-series reference in tests/simulation/test_accelerating.cpp, both forms).
  /// Switching it off is only for studies of the term itself.
  void set_convective_damping(bool on) { convective_ = on; }

 private:
  // Everything that depends only on the step size (beta dt^2, gamma dt).
  struct StepFactors {
    double beta_dt2 = -1, gamma_dt = -1;
    std::shared_ptr<const EffectiveOperator> bridge;
    Matrix AvC, AvK;  ///< A_v^-1 C_v, A_v^-1 K_v
    Matrix Z;         ///< A_v^-1 B
    Matrix H;         ///< B^T A_v^-1 B
    Matrix AvQ;       ///< A_v^-1 Q: column k, vehicle k's inertia couples per m/s^2
  };
  void prepare_step(double beta_dt2, double gamma_dt);
  /// Relative displacement and rate of every channel for the state (d, v) into delta_,
  /// rate_; U^T d, U^T v and (dU/dx)^T d are taken from Ud_, Uv_, Uslope_d_ when
  /// `bridge_projected`.
  void channel_kinematics(const Vector& d, const Vector& v, bool bridge_projected);
  /// Modal form: G = U^T A^-1 U from the cached products of the channels' coefficient
  /// vectors (recomputed only for channels that entered a new deck interval).
  void modal_influence(const Vector& inverse_diagonal);
  /// The active-set system S F_A = rhs of one step, eliminated: S = I + diag(s) (G + H) on
  /// the active channels depends on the tyres' positions and the active set only, not on the
  /// road, so a lockstep group's runs with the same active set share one elimination
  /// (VbiGroup), and each run only substitutes its own right-hand side.
  struct ForceFactor {
    long epoch = -1;          ///< the solve it was made in (a group's step, a run's call)
    std::vector<int> active;  ///< the active channels it is for
    /// Top-left na x na: the multipliers below the diagonal (where they were used), the
    /// eliminated rows on and above it; row-major, as the elimination works on rows.
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> lu;
    std::vector<int> pivot;  ///< row swapped with row k at step k
    /// Room for `channels` channels, so that no step allocates.
    void size_for(int channels);
  };
  /// Gaussian elimination with partial pivoting of the na x na system in f.lu.
  static void factor_forces(ForceFactor& f, int na);
  /// rhs_ = S^-1 rhs_ through f: the row operations of factor_forces in their order, so the
  /// solution has the bits of eliminating S and rhs_ together.
  void substitute_forces(const ForceFactor& f, int na);
  /// The step from the channel kinematics on: the vehicles' load-free accelerations, the
  /// contact forces and the active set (into F_, wf_, last_force_), with the channels'
  /// influence G = U^T A_b^-1 U (this run's G_, or a lockstep group's shared one). `factor`
  /// (this run's own, or the group's) is reused when it was made in the same `epoch` for the
  /// same active set, and made there otherwise.
  void contact_forces(double t, double beta_dt2, double gamma_dt, const Vector& dp,
                      const Vector& vp, const Matrix& G, ForceFactor& factor, long epoch);
  /// a_v = a_v0 + A_v^-1 B F into the vehicle part of a.
  void vehicle_acceleration(Vector& a) const;
  friend class VbiGroup;  // drives the step's phases for several runs at once

  const BridgeRepresentation& bridge_;
  const ModalBridge* modal_;  ///< the bridge if it is modal (its diagonals are read), else null
  std::vector<VehicleInstance> vehicles_;
  std::shared_ptr<const road::Profile> road_;
  int bridge_size_ = 0;
  int vehicle_dofs_ = 0;
  std::vector<int> vehicle_offset_;
  TyreChannels channels_;
  Matrix Mv_, Cv_, Kv_;  ///< block-diagonal over all vehicles, tyres taken out
  /// Column k: vehicle k's longitudinal inertia couples per unit acceleration
  /// (AssembledVehicle::inertia_load, docs/vehicle-motion.md).
  Matrix Qv_;
  Vector accelerations_;  ///< per vehicle at the current step, m/s^2
  /// Longitudinal inertia couples on the vehicle DOFs at t.
  Vector inertia_load(double t) const;
  StepFactors factors_;
  bool convective_ = true;
  long unsettled_steps_ = 0;

  // Work arrays of one step, sized in the constructor.
  Vector ib_, av0_;
  Matrix R_;  ///< full form: [-internal force | U], solved in place to [a_b0 | Y]
  Matrix X_;  ///< modal form: [d | v | a_b0]
  Matrix P_;  ///< modal form: U^T X_
  Matrix Q_;  ///< modal form: coefficients^T A^-1 coefficients (4 count square)
  bool q_valid_ = false;
  Vector wf_, Uwf_;  ///< per channel W + F of active channels; bridge load U wf
  Matrix G_;         ///< U^T A_b^-1 U
  Vector Ud_, Uv_, Uslope_d_, Bd_, Bv_, Uab0_, Bav0_, delta_, rate_;
  Vector f0_, s_, W_, F_, last_force_;
  std::vector<char> act_;
  std::vector<int> active_list_;
  ForceFactor factor_;  ///< a run's own (solve_acceleration)
  long epoch_ = 0;      ///< solve_acceleration's calls
  Vector rhs_;
};

}  // namespace vbi::coupling
