#pragma once
// Running one case: assemble and analyse the bridge once, then integrate the
// coupled system for each roughness realisation.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vbi/coupling/bridge_representation.h"
#include "vbi/coupling/vbi_system.h"
#include "vbi/fem/assembly.h"
#include "vbi/fem/modal.h"
#include "vbi/road/profile_cache.h"
#include "vbi/simulation/case_spec.h"
#include "vbi/simulation/envelope.h"

namespace vbi::simulation {

struct ProbeMaxima {
  double deflection_min_m = 0, deflection_max_m = 0;
  double velocity_absmax_m_s = 0, acceleration_absmax_m_s2 = 0;
  double deflection_static_min_m = 0;  ///< NaN when the quasi-static crossing was not run
  double daf = 0;                      ///< NaN likewise
};

struct VehicleOutcome {
  std::string name;
  double body_vertical_acceleration_absmax_m_s2 = 0;
  int contact_losses = 0;
  std::vector<coupling::ContactLoss> events;
};

/// One recorded instant for the renderer: bridge coordinates and vehicle DOFs.
struct FrameRecord {
  double t = 0;
  Eigen::VectorXd bridge;
  std::vector<Eigen::VectorXd> vehicles;
};

struct History {
  std::vector<std::string> columns;  ///< "t_s", "PROBE.w_m", ..., vehicle channels
  std::vector<std::vector<double>> rows;
};

struct RealisationResult {
  unsigned seed = 0;
  std::map<std::string, ProbeMaxima> probes;
  std::vector<VehicleOutcome> vehicles;
  History history;                  ///< filled when asked for
  std::vector<FrameRecord> frames;  ///< filled when asked for
  Envelope envelope;                ///< along the first vehicle's lane, with the history
  double dt_s = 0;
  long steps = 0;
  long unsettled_contact_steps = 0;
};

/// A bridge's analysis: the assembled model, its modes and the coupled representation
/// built from them, hundreds of MB for the arch. Read-only once built. Cases with the same
/// bridge and the same modal and damping keys (the points of a sweep over speeds, seeds,
/// lanes or vehicles) share one, so a 77-point sweep holds 7 of them, not 77.
struct BridgeAnalysis {
  fem::AssembledModel system;
  /// Per-mode data of every mode found; of the shapes only `rows`: the kept DOFs
  /// (ShapeScope) of the first kDeckModes modes (the deck-modes CSV). The
  /// retained modes' rows live in `bridge`. No DOFs x modes matrix is kept (issue 11).
  fem::ModalResult modes;
  int modes_used = 0;  ///< modes retained by the modal representation
  std::unique_ptr<coupling::BridgeRepresentation> bridge;
};

/// Modes whose shapes BridgeAnalysis::modes keeps (the deck-modes CSV's count).
inline constexpr int kDeckModes = 12;

/// Which mode-shape rows a modal bridge keeps: every DOF's (full displacements: frames),
/// or those of the deck lines under the lateral positions the runs read (tyre paths,
/// probes, the first lane's envelopes), which is all a numbers-only run needs.
struct ShapeScope {
  bool every_dof = true;
  /// With every_dof false: lateral positions (m) read besides the case's own
  /// (deck_positions), e.g. those of the other cases sharing the analysis.
  std::vector<double> deck_y;
  static ShapeScope deck(std::vector<double> y = {}) { return {false, std::move(y)}; }
};

/// `mode_cache`: folder of the mode cache (vbi/fem/mode_cache.h); empty: no cache.
std::shared_ptr<const BridgeAnalysis> analyse_bridge(const CaseSpec& spec,
                                                     const std::filesystem::path& mode_cache = {},
                                                     const ShapeScope& scope = {});
/// The same on the bridge's system assembled beforehand (by assemble_bridge).
std::shared_ptr<const BridgeAnalysis> analyse_bridge(const CaseSpec& spec,
                                                     fem::AssembledModel system,
                                                     const std::filesystem::path& mode_cache,
                                                     const ShapeScope& scope);
/// The case's bridge checked (its deck) and assembled: the first step of analyse_bridge.
fem::AssembledModel assemble_bridge(const CaseSpec& spec);

/// The lateral positions (m) at which a case's runs read the deck: each tyre's path, each
/// probe, and the first vehicle's lane (envelopes, deck-modes CSV).
std::vector<double> deck_positions(const CaseSpec& spec);

/// True when analyse_bridge gives the same result for both: the same bridge object and the
/// same representation, mode selection and damping.
bool same_bridge_analysis(const CaseSpec& a, const CaseSpec& b);

/// Everything shared by the realisations of a case. Once built it is only read, so
/// run_realisation may be called on one PreparedCase from several threads at once.
class PreparedCase {
 public:
  /// `mode_cache`: folder of the mode cache (vbi/fem/mode_cache.h); empty: no cache.
  explicit PreparedCase(const CaseSpec& spec, const std::filesystem::path& mode_cache = {},
                        const ShapeScope& scope = {});
  /// On an analysis of spec's bridge (same_bridge_analysis with the case it was made for).
  PreparedCase(const CaseSpec& spec, std::shared_ptr<const BridgeAnalysis> analysis);
  const CaseSpec& spec() const { return spec_; }
  const fem::AssembledModel& system() const { return analysis_->system; }
  /// The case's modes (BridgeAnalysis::modes: per-mode data, the first modes' deck rows).
  const fem::ModalResult& modes() const { return analysis_->modes; }
  /// Modes retained by the modal representation.
  int modes_used() const { return analysis_->modes_used; }
  /// Read-only after construction: runs on several threads share it.
  const coupling::BridgeRepresentation& bridge() const { return *analysis_->bridge; }
  const std::shared_ptr<const BridgeAnalysis>& analysis() const { return analysis_; }
  /// The coupled vehicles, assembled and placed.
  const std::vector<coupling::VehicleInstance>& vehicles() const { return vehicles_; }
  double dt_s() const { return dt_; }
  long steps() const { return steps_; }
  double end_time_s() const { return dt_ * static_cast<double>(steps_); }
  /// The road of realisation `seed` (null for a smooth road).
  std::shared_ptr<const road::Profile> road(unsigned seed) const;
  /// road() then takes its roughness tables from `tables`, shared with the other cases of a
  /// study (road::FftProfileCache: one per seed, as long as the longest case's stretch, the
  /// same numbers at every station the case reads). `seeds`: those the case will run, reserved
  /// in `tables`; call for every case before any run starts. Null: each road() tabulates its
  /// own.
  void share_road_tables(std::shared_ptr<road::FftProfileCache> tables,
                         const std::vector<unsigned>& seeds);
  unsigned base_seed() const;
  /// Quasi-static (no inertia, smooth road) minimum deflection per probe (m); empty if not asked
  /// for.
  const std::map<std::string, double>& static_minima() const { return static_min_; }
  /// The deck line the envelopes are recorded on: the first vehicle's lane, 201 stations.
  const DeckLine& deck_line() const { return deck_line_; }

 private:
  const CaseSpec& spec_;
  std::shared_ptr<const BridgeAnalysis> analysis_;
  std::vector<coupling::VehicleInstance> vehicles_;
  double dt_ = 0;
  long steps_ = 0;
  std::map<std::string, double> static_min_;
  DeckLine deck_line_;
  std::shared_ptr<road::FftProfileCache> road_tables_;
  /// The stretch (m) road() tabulates the roughness on.
  std::pair<double, double> road_stretch() const;
};

struct RunOptions {
  bool record_history = true;
  /// Envelopes along the deck line, at the history cadence (only when the history is recorded).
  bool record_envelope = true;
  double frame_rate = 0;                   ///< frames per second to record (0 = none)
  std::function<void(long step)> on_step;  ///< progress, called after every step
};

/// Integrates one roughness realisation. Thread-safe for one `prepared` shared by several
/// threads: all per-run state lives in the run's own VbiSystem and observers.
RealisationResult run_realisation(const PreparedCase& prepared, unsigned seed,
                                  const RunOptions& options);

/// Integrates several realisations of one case (options[k] for seeds[k]) in lockstep
/// (coupling::VbiGroup) where the bridge is modal: their tyres stand at the same place at
/// every step, so the contact geometry and the bridge rows under the tyres are evaluated
/// once per step for all of them. Each result is bit for bit run_realisation's for its seed.
/// If a realisation diverges, the others still run to the end; then the error of the first
/// (in seed order) that failed is thrown, naming its seed. Thread-safe as run_realisation.
std::vector<RealisationResult> run_realisations(const PreparedCase& prepared,
                                                const std::vector<unsigned>& seeds,
                                                const std::vector<RunOptions>& options);

}  // namespace vbi::simulation
