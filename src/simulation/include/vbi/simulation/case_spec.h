#pragma once
// A case as read from a scene: everything needed to run it, already checked.
// A study is several cases compared against a baseline.
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vbi/bridges/bridge.h"
#include "vbi/core/error.h"
#include "vbi/integration/newmark.h"
#include "vbi/road/profile.h"
#include "vbi/vehicle/vehicle.h"

namespace vbi::simulation {

enum class Representation { kModal, kFull };

struct VehicleSpec {
  std::string name;
  std::string preset;  ///< preset name, or "" for an inline model
  vehicle::VehicleModel model;
  double speed_m_s = 0.0;
  int direction = 1;
  std::string lane;
  double lane_y = 0.0;  ///< m, resolved from the lane and the offset
  double start_m =
      0.0;  ///< m, reference point's distance past the deck entry at t = 0 (negative: before)
};

struct RoadSpec {
  std::optional<road::RoughnessSpec> roughness;
  std::vector<road::Feature> features;
  double patch_length_m = 0.0;
  std::string profile_csv;  ///< when set, replaces the harmonic roughness
  std::string class_name;   ///< "B", or "" for an explicit G_d(n0)
  std::string level;        ///< "lower", "geometric-mean", "upper", or ""
};

struct DampingSpec {
  double ratio = 0.02;  ///< modal damping ratio where no Rayleigh pair is given
  std::optional<std::pair<double, double>> rayleigh_hz;  ///< (f1, f2): same ratio at both, Rayleigh
};

struct AnalysisSpec {
  Representation representation = Representation::kModal;
  int modes = 0;                   ///< lowest N modes (0: use max_frequency_hz)
  double max_frequency_hz = 30.0;  ///< all modes below this (when modes == 0)
  DampingSpec damping;
  integration::NewmarkParameters newmark;
  std::string newmark_name = "average-acceleration";
  double dt_s = 0.0;               ///< 0 = chosen from the highest retained frequency
  double steps_per_period = 20.0;  ///< for the automatic step: dt = 1 / (steps_per_period * f_high)
  double tail_s = 0.0;             ///< free vibration after the last axle leaves the deck
  int output_every = 1;            ///< history rows every k steps
  bool quasi_static = true;        ///< compute deflection_static_min_m and daf
  /// Largest estimated work of a case, in DOF-steps (see work_estimate.h): > 0.
  double max_work = 2e11;
  /// Largest number of values held in memory for the outputs (history cells, frame
  /// coordinates): > 0; 5e8 doubles are 4 GB.
  double max_stored_values = 5e8;
  SourceLocation work_where;  ///< where a refusal points: the key that sets the step count
  std::string work_key;       ///< its key path
};

/// A camera key frame as read (vbi::render::CameraKey is made from it by vbi::media).
struct CameraKeySpec {
  double time_s = 0;                           ///< s
  std::string preset;                          ///< a camera preset, or empty with eye and target
  std::optional<Eigen::Vector3d> eye, target;  ///< m, global
  double fov_deg = 0;                          ///< 0 = the preset's
};

struct RenderSpec {
  bool enabled = true;
  int width = 1280, height = 720;
  int msaa = 4;
  double fps = 25.0;
  std::string camera = "three-quarter";
  double amplification = 0.0;  ///< 0 = automatic
  /// Scale of the vehicles' own motion relative to the deck: kept apart from the bridge's
  /// factor, which at x1000 would turn a truck's millimetre bounce into metres.
  double vehicle_amplification = 10.0;
  double duration_s = 0.0;  ///< 0 = the whole run
  std::vector<std::string> stills_cameras{"three-quarter", "tracking"};
  /// Camera key frames (see CameraKeySpec); empty = the `camera` preset throughout.
  std::vector<CameraKeySpec> camera_path;
  bool inset = true;  ///< picture-in-picture close-up of the first vehicle
  bool strip = true;  ///< deflection history at the first probe under the 3D view
  /// Playback speed (simulated s per video s: 0.25 = a quarter of real time) over the slow
  /// window and outside it.
  double slow_motion = 0.25, fast_forward = 4.0;
  /// s, length of the slow window, centred on the first vehicle over the first probe.
  double slow_window_s = 2.0;
  /// Explicit time map, pairs (simulated s, video s) increasing in both; overrides the
  /// three keys above when not empty.
  std::vector<std::pair<double, double>> time_map;
};

struct MonteCarloSpec {
  int realisations = 1;  ///< roughness seeds per case (>= 1); 1 = the single realisation
  /// Seed of the first realisation (then +1, +2, ...); unset = the road's own seed.
  std::optional<unsigned> first_seed;
};

struct CaseSpec {
  std::string name;
  std::string label;
  std::string description;
  std::filesystem::path scene_file;
  std::string bridge_type;
  std::shared_ptr<const bridges::GeneratedBridge> bridge;
  std::vector<VehicleSpec> vehicles;
  RoadSpec road;
  AnalysisSpec analysis;
  RenderSpec render;
  MonteCarloSpec monte_carlo;
};

struct SchemeSpec {
  std::string name;
  std::string label;
  std::vector<std::string> cases;
};

struct PaperValues {
  double deflection_min_m = 0, velocity_absmax_m_s = 0, acceleration_absmax_m_s2 = 0;
};

struct StudySpec {
  std::string title;
  std::filesystem::path scene_file;
  bool is_study = false;  ///< false: a single-case scene
  std::string baseline;   ///< studies only
  std::vector<CaseSpec> cases;
  std::vector<SchemeSpec> schemes;
  std::string paper_source;
  std::map<std::string, PaperValues> paper_values;
  std::vector<std::string> assumptions;
  std::string side_by_side;  ///< case shown beside the baseline in the side-by-side animation
};

}  // namespace vbi::simulation
