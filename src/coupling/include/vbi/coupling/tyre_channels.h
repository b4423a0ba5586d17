#pragma once
// The tyres as contact channels, apart from the coupled eliminator (VbiSystem):
// where each tyre touches the deck, the bridge row U of that point, the road
// under it, which tyres are on the road (the active set), and the log of
// contact losses.
//
// Each tyre gives a vertical and (if ky > 0) a lateral channel. The relative
// displacement of a channel is delta = U.q_bridge + r(x) - B.x_vehicle (deck
// motion at the contact point through the element shape functions, plus
// roughness, minus the tyre's upper end).
//
// Contact geometry: along one deck interval (the same beams under the tyre) the
// point's weights are the beams' cubic shape functions, so U(x) is one cubic
// polynomial in x with vector coefficients. A channel keeps the four coefficient
// vectors of the interval it is on and evaluates U (and dU/dx) each step by
// Horner's rule; it re-projects only when it crosses into the next interval.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "vbi/coupling/bridge_representation.h"
#include "vbi/fem/deck.h"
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
  /// Forward speed (m/s) at time t (s), from `motion` (docs/vehicle-motion.md).
  double speed_at(double t) const;
  double acceleration_at(double t) const;  ///< m/s^2, along the travel direction
  /// Time (s) the reference point has travelled s metres (+inf if the vehicle stops before).
  double time_to_travel(double s) const;
  /// Global X of the reference point (front axle) at time t.
  double reference_x(double t) const;
  /// Global X of a tyre at time t.
  double tyre_x(std::size_t tyre, double t) const;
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

class TyreChannels {
 public:
  struct Channel {
    int vehicle = 0;
    int tyre = 0;
    int flat_tyre = 0;  ///< index over all tyres of all vehicles
    bool vertical = true;
    double k = 0, c = 0;       ///< N/m, N s/m
    double preload = 0;        ///< N: W for vertical channels, 0 for lateral
    double r = 0, r_rate = 0;  ///< road height (m) and its rate (m/s), vertical channels
    double x = 0, y = 0;       ///< m, contact point (global X, Y)
    double x_rate = 0;         ///< m/s, dx/dt of the contact point
    bool on_deck = false;
  };

  /// `road` may be null (smooth). The model, deck, bridge and vehicles must outlive this.
  TyreChannels(const fem::Model& model, const fem::Deck& deck, const BridgeRepresentation& bridge,
               const std::vector<VehicleInstance>& vehicles,
               std::shared_ptr<const road::Profile> road, int vehicle_dofs,
               const std::vector<int>& vehicle_offset);

  int count() const { return static_cast<int>(channels_.size()); }
  const Channel& channel(int i) const { return channels_[static_cast<std::size_t>(i)]; }
  // U, its slope and the coefficients are stored with a leading dimension rounded up to eight
  // (zero rows past the bridge's size), so that every column starts on a 64-byte line: the
  // AVX-512 sweep's loads of misaligned columns each touched two lines.
  /// Bridge rows of the channels at the last update (bridge size x count; zero off the deck).
  Eigen::Ref<const Matrix> U() const { return U_.topRows(nb_); }
  /// d U / d x (per m) at the last update with the slope and without `products`: the deck
  /// slope under each contact point (with `products` only its product with d is formed).
  Eigen::Ref<const Matrix> U_slope() const { return dU_.topRows(nb_); }
  /// U of channel i is coefficients().middleCols(4 i, 4) * powers().segment(4 i, 4).
  Eigen::Ref<const Matrix> coefficients() const { return coeff_.topRows(nb_); }
  const Vector& powers() const { return powers_; }
  /// Whether channel i's coefficients changed in the last update (it entered a new interval).
  bool moved(int i) const { return moved_[static_cast<std::size_t>(i)] != 0; }
  /// Vehicle rows of the channels (vehicle DOFs x count), constant.
  const Matrix& B() const { return B_; }

  /// Bridge vectors (size of the bridge) to dot with each channel's new row U_i while it is
  /// evaluated, and where the products go (one per channel): the modal step's U^T d, U^T v,
  /// U^T a and (with the slope) (dU/dx)^T d in the same sweep over memory as U itself.
  struct RowProducts {
    const double *d = nullptr, *v = nullptr, *a = nullptr;
    double *ud = nullptr, *uv = nullptr, *ua = nullptr;
    double* us = nullptr;  ///< (dU/dx)^T d per channel (1/m times d), filled with the slope
  };
  /// Moves every channel to time t: contact point, U, road height and rate, and dU/dx
  /// if `with_slope` (as a matrix without `products`, as its product with d with them);
  /// also the products of U with `products`' vectors if given.
  void update(double t, bool with_slope, const RowProducts* products = nullptr);
  /// The same for a lockstep group of `members` runs that differ only in their roads (so
  /// every tyre is at the same place in all of them): U is evaluated once, and products[k]
  /// gets run k's products, each bit for bit what update(t, with_slope, &products[k]) would
  /// give. This object's own road heights are set as by update(); the other runs' channels
  /// take their positions with follow(). `blocks` (optional): the members' d, v and a also
  /// laid out as kernels::load_free_blocks does it, which the sweep then reads instead.
  void update(double t, bool with_slope, const RowProducts* products, int members,
              const double* blocks = nullptr);
  /// A run of a lockstep group whose geometry `leader` holds (updated to the same time):
  /// the contact points, their rates and whether they are on the deck are copied, the road
  /// heights and rates read from this run's road. U, its slope and the coefficients are not
  /// kept here (they are the leader's).
  void follow(const TyreChannels& leader);

  /// Active set: a tyre is on the road (both of its channels follow its vertical one).
  bool active(int channel) const { return active_[channels_[channel].flat_tyre] != 0; }
  void set_active(int channel, bool on) { active_[channels_[channel].flat_tyre] = on ? 1 : 0; }

  /// Commits the accepted step: tyre forces (`force` per channel, beyond the preload)
  /// and the loss log.
  void accept(double t, const Vector& force);
  const std::vector<ContactLoss>& losses() const { return losses_; }
  const std::vector<std::vector<TyreState>>& tyre_states() const { return tyre_states_; }

 private:
  struct Interval {
    double x_lo = 1, x_hi = 0;  ///< empty until first used
  };
  void locate(std::size_t i);

  const fem::Model& model_;
  const fem::Deck& deck_;
  const BridgeRepresentation& bridge_;
  const std::vector<VehicleInstance>& vehicles_;
  std::shared_ptr<const road::Profile> road_;
  std::vector<Channel> channels_;
  std::vector<Interval> interval_;
  Matrix coeff_;   ///< bridge size x 4 count: columns 4i..4i+3 are channel i's C_0..C_3
  Vector powers_;  ///< 4 count: 1, s, s^2, s^3 of each channel (zero off the deck)
  std::vector<char> moved_;
  std::vector<CubicTerm> poly_;  ///< work array of locate(): the DOFs of one interval
  /// Work arrays of update() with products (sized once): the channels whose rows are swept
  /// together after the positions are known, each channel's s and its four dots.
  std::vector<int> horner_channel_;
  std::vector<double> row_s_, row_dots_;
  /// Lockstep work arrays: the members' vectors and dots (sized on first use).
  std::vector<const double*> member_d_, member_v_, member_a_;
  std::vector<double> member_dots_;
  /// Road height and rate of channel i at its current contact point (vertical channels).
  void read_road(Channel& ch) const;
  /// update()'s sweep over the rows for several members (kernels::horner_dots_shared).
  void sweep_shared(bool with_slope, const RowProducts* products, int members,
                    const double* blocks);
  Matrix U_, dU_, B_;
  Eigen::Index nb_ = 0;       ///< bridge size (U_, dU_ and coeff_ have it rounded up to eight rows)
  std::vector<char> active_;  ///< per flat tyre
  std::vector<int> open_loss_;
  std::vector<ContactLoss> losses_;
  std::vector<std::vector<TyreState>> tyre_states_;
};

}  // namespace vbi::coupling
