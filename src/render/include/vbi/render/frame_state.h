#pragma once
// One instant of a simulation as the renderer needs it.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vbi/vehicle/vehicle.h"

namespace vbi::render {

struct VehicleFrame {
  const vehicle::VehicleModel* model = nullptr;          ///< must outlive the render() call
  const vehicle::AssembledVehicle* assembled = nullptr;  ///< may be null for a rigid vehicle
  /// m, global: undeformed road point of the vehicle reference (front axle centre).
  Eigen::Vector3d reference_position = Eigen::Vector3d::Zero();
  int direction = 1;  ///< +1: vehicle x along global +X; -1: along -X
  /// Vehicle DOFs (m, rad) in static-equilibrium coordinates; empty = at rest.
  Eigen::VectorXd dofs;
};

/// A deflection history at the probe for the strip under the 3D view.
struct ProbeTrace {
  std::string label;                 ///< legend text (case label in a side-by-side frame)
  std::vector<double> time_s;        ///< s, increasing
  std::vector<double> deflection_m;  ///< m, same length as time_s
  double peak_m = 0;                 ///< m, the signed value of largest magnitude
  double peak_time_s = 0;            ///< s
};

struct FrameState {
  double time_s = 0;     ///< s, printed on the frame
  std::string title;     ///< case label, printed on the frame
  double speed_m_s = 0;  ///< m/s, printed on the frame (as km/h too)
  /// Full bridge DOF vector (6 per node, m and rad); empty = undeformed.
  Eigen::VectorXd bridge_displacement;
  std::vector<VehicleFrame> vehicles;
  /// The probe drawn as a marker: name and deck position (m, global x and y).
  std::string probe_name;
  std::optional<Eigen::Vector2d> probe_xy;
  /// Histories for the strip: [0] this case (its peak is printed), then others.
  std::shared_ptr<const std::vector<ProbeTrace>> traces;
  /// One extra line under the title, e.g. "still at the peak deflection".
  std::string note;
};

}  // namespace vbi::render
