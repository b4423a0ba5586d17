#pragma once
// The coupled vehicle-bridge system (paper Eq. 29) as a SecondOrderSystem.
// State = [bridge coordinates; vehicle 0 DOFs; vehicle 1 DOFs; ...].
//
// Each tyre couples through a vertical and (if ky > 0) a lateral channel. The
// relative displacement of a channel is delta = U.q_bridge + r(x) - B.x_vehicle
// (deck motion at the contact point through the element shape functions, plus
// roughness, minus the tyre's upper end), and the tyre force is
// P = W + k delta + c delta' (W: static load). Contact is unilateral: a tyre
// whose force would pull leaves the road and carries nothing until it touches
// again. Per step the new accelerations are found by block elimination: one
// bridge solve for the load-free part, one per active channel for its influence
// (Y = A^-1 U), then a small dense system for the channel forces and vehicle
// accelerations; the active set is iterated until consistent.
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "vbi/coupling/bridge_representation.h"
#include "vbi/fem/deck.h"
#include "vbi/integration/newmark.h"
#include "vbi/road/profile.h"
#include "vbi/vehicle/motion.h"
#include "vbi/vehicle/vehicle.h"

namespace vbi::coupling {

struct VehicleInstance {
  std::string name;
  vehicle::VehicleModel model;
  vehicle::AssembledVehicle assembled;
  double speed = 0.0;  ///< m/s, > 0: the start speed (the whole run's when `motion` is empty)
  /// Longitudinal motion law (acceleration, braking, speed profile); empty = constant `speed`.
  vehicle::Motion motion;
  int direction = 1;     ///< +1 travels along +X, -1 along -X
  double lane_y = 0.0;   ///< m, global Y of the vehicle centreline
  double start_x = 0.0;  ///< m, global X of the vehicle reference point at t = 0
  /// Global X of a tyre at time t.
  double tyre_x(std::size_t tyre, double t) const;
  /// Global X of the reference point (front axle) at time t.
  double reference_x(double t) const;
  double speed_at(double t) const;         ///< m/s, along the travel direction
  double acceleration_at(double t) const;  ///< m/s^2, along the travel direction
  /// Time (s) the reference point has travelled s metres (+inf if the vehicle stops before).
  double time_to_travel(double s) const;
  double tyre_y(std::size_t tyre) const;
  /// Road track of a tyre: 0 left of the vehicle centreline (or on it), 1 right.
  int tyre_track(std::size_t tyre) const;
};

struct ContactLoss {
  std::string vehicle;
  std::string tyre;
  double t_start = 0.0;  ///< s
  double duration = -1;  ///< s; < 0 while still airborne at the end
};

/// Per-tyre forces of the last accepted step (N, compressive positive).
struct TyreState {
  double vertical_force = 0.0;
  bool in_contact = true;
};

class VbiSystem : public integration::SecondOrderSystem {
 public:
  /// `road` may be null for a smooth road. The model, deck and bridge must outlive the system.
  VbiSystem(const fem::Model& model, const fem::Deck& deck, BridgeRepresentation& bridge,
            std::vector<VehicleInstance> vehicles, std::shared_ptr<const road::Profile> road);

  int size() const override { return bridge_size_ + vehicle_dofs_; }
  void initial_acceleration(double t0, const Vector& d0, const Vector& v0, Vector& a0) override;
  void solve_acceleration(double t, const integration::StepCoefficients& c, const Vector& d_pred,
                          const Vector& v_pred, Vector& a) override;
  void accept_step(double t, const Vector& d, const Vector& v, const Vector& a) override;
  std::string dof_name(int i) const override;
  double displacement_limit() const override { return 100.0; }

  int bridge_size() const { return bridge_size_; }
  /// Index of vehicle k's first DOF in the state vector.
  int vehicle_offset(std::size_t k) const { return vehicle_offset_[k]; }
  const std::vector<VehicleInstance>& vehicles() const { return vehicles_; }
  /// Vehicle DOFs in static equilibrium on the road profile at t (bridge undeformed).
  Vector equilibrium_state(double t) const;
  const std::vector<ContactLoss>& contact_losses() const { return losses_; }
  const std::vector<std::vector<TyreState>>& tyre_states() const { return tyre_states_; }
  /// Largest vehicle natural frequency (Hz) including tyre stiffness on a rigid road.
  double highest_vehicle_frequency_hz() const;
  /// Number of active-set iterations that did not settle (should stay 0).
  long unsettled_steps() const { return unsettled_steps_; }

 private:
  struct Channel {
    int vehicle = 0;
    int tyre = 0;
    bool vertical = true;
    double k = 0, c = 0;
    double preload = 0;        ///< W for vertical channels, 0 for lateral
    Vector B;                  ///< over the vehicle's DOFs
    Vector U;                  ///< bridge coordinates (zero off the deck)
    double r = 0, r_rate = 0;  ///< road height and its rate (vertical channels)
    bool on_deck = false;
  };
  void update_channels(double t);
  double channel_delta(const Channel& ch, const Vector& d, const Vector& v, double* rate) const;
  Vector vehicle_part(const Vector& full, std::size_t k) const;
  /// Longitudinal inertia couples on the vehicle DOFs at t (docs/vehicle-motion.md).
  Vector inertia_load(double t) const;

  const fem::Model& model_;
  const fem::Deck& deck_;
  BridgeRepresentation& bridge_;
  std::vector<VehicleInstance> vehicles_;
  std::shared_ptr<const road::Profile> road_;
  int bridge_size_ = 0;
  int vehicle_dofs_ = 0;
  std::vector<int> vehicle_offset_;
  std::vector<Channel> channels_;
  std::vector<char> active_;     ///< per tyre (both channels follow the vertical one)
  std::vector<int> tyre_index_;  ///< flat tyre index base per vehicle
  Matrix Mv_, Cv_, Kv_;          ///< block-diagonal over all vehicles
  Eigen::LDLT<Matrix> Av_factor_;
  double prepared_beta_dt2_ = -1, prepared_gamma_dt_ = -1;
  std::vector<ContactLoss> losses_;
  std::vector<int> open_loss_;  ///< per tyre: index into losses_ or -1
  std::vector<std::vector<TyreState>> tyre_states_;
  std::vector<double> last_force_;  ///< per channel, from the last solve
  long unsettled_steps_ = 0;
};

}  // namespace vbi::coupling
