#pragma once
// A vehicle as data: rigid bodies with a chosen subset of DOFs, linear
// spring-dampers between bodies, tyres (spring-dampers down to contact points).
// Vehicle axes: x forward, y to the left, z up; positions relative to the
// vehicle reference point (front axle, on the road surface).
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace vbi::vehicle {

enum class BodyDof { kLateral, kVertical, kRoll, kPitch, kYaw };

struct Body {
  std::string name;
  double mass = 0.0;                                 ///< kg, > 0
  double roll_inertia = 0.0;                         ///< kg m^2 about x (needed if kRoll)
  double pitch_inertia = 0.0;                        ///< kg m^2 about y (needed if kPitch)
  double yaw_inertia = 0.0;                          ///< kg m^2 about z (needed if kYaw)
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< m, centre of mass
  Eigen::Vector3d size = Eigen::Vector3d(1, 1, 1);   ///< m, drawing box only
  std::vector<BodyDof> dofs;
};

/// Linear spring-damper between two bodies acting at `position` (m, vehicle axes).
/// Vertical and lateral parts are independent; zero means absent.
struct Suspension {
  int body_upper = -1;  ///< index into bodies
  int body_lower = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double kz = 0.0, cz = 0.0;  ///< N/m, N s/m
  double ky = 0.0, cy = 0.0;
};

/// Tyre: spring-damper from a body down to the road at `position` (x station
/// along the vehicle, y track offset). Massless wheel. z is only used by the
/// lateral spring (height where it acts; 0 = road surface, the contact patch).
struct Tyre {
  std::string name;
  int body = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double kz = 0.0, cz = 0.0;
  double ky = 0.0, cy = 0.0;
  double radius = 0.5;  ///< m, drawing only
  double width = 0.3;   ///< m, drawing only
};

struct VehicleModel {
  std::string name;
  std::vector<Body> bodies;  ///< bodies[0] is the main body (results contract)
  std::vector<Suspension> suspensions;
  std::vector<Tyre> tyres;
  /// Constant force model: if true, no DOFs; each tyre carries `constant_load` (N).
  bool moving_force = false;
  std::vector<double> constant_load;  ///< N, per tyre, only for moving_force
};

/// Assembled equations in static-equilibrium coordinates on a rigid road: K and C include the
/// tyres (the paper's K_v, C_v), so road input w_t enters as sum_t B_t (k_t w_t + c_t w_t').
struct AssembledVehicle {
  Eigen::MatrixXd M, C, K;  ///< n x n (n = number of vehicle DOFs)
  /// Per tyre: vertical displacement of the tyre's upper end = bz . x; lateral = by . x.
  std::vector<Eigen::VectorXd> bz, by;
  std::vector<double> static_load;  ///< N, compressive tyre force at rest on a rigid level road
  /// Generalized force on the DOFs per unit forward acceleration (N m per m/s^2 on pitch DOFs):
  /// the d'Alembert force -m a at each body's centre of gravity, reacted at the road, is the
  /// couple -m a h (h = centre height above the road); docs/vehicle-motion.md.
  Eigen::VectorXd inertia_load;
  /// N per m/s^2, per tyre: static change of the tyre load under a unit forward acceleration
  /// (K x = inertia_load on a rigid road); sums to zero, negative on the front axle.
  std::vector<double> load_transfer;
  std::vector<std::string> dof_names;  ///< "body.vertical", ...
  int main_body_vertical_dof = -1;     ///< -1 if the main body has no vertical DOF
  /// Per body and BodyDof, the DOF index or -1.
  std::vector<std::array<int, 5>> body_dof_index;
  int size() const { return static_cast<int>(M.rows()); }
};

/// Validates (throws vbi::InputError naming the item) and assembles. Static tyre
/// loads come from the vehicle's own weight, g = 9.81 m/s^2.
AssembledVehicle assemble(const VehicleModel& model);

/// Small-rotation displacement (x, y, z) of a point (vehicle axes) rigidly attached to a body.
Eigen::Vector3d body_point_displacement(const VehicleModel& model, const AssembledVehicle& av,
                                        int body, const Eigen::Vector3d& point,
                                        const Eigen::VectorXd& x);

inline constexpr double kGravity = 9.81;  ///< m/s^2

}  // namespace vbi::vehicle
