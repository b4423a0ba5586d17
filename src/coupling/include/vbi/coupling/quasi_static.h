#pragma once
// The same vehicles crossing without inertia: each tyre's static load moved
// along its path over the undeformed road. The probe response is an influence
// line (Maxwell-Betti: solve K y = probe weights once), so a crossing costs one
// factorization and one solve however fine the sampling; along each tyre's path the line
// is a cubic per deck interval, fitted once per interval.
#include <vector>

#include "vbi/coupling/vbi_system.h"
#include "vbi/fem/assembly.h"
#include "vbi/fem/deck.h"

namespace vbi::coupling {

class InfluenceLine {
 public:
  /// Throws vbi::SolverError if the structure is a mechanism.
  InfluenceLine(const fem::Model& model, const fem::AssembledModel& system, const fem::Deck& deck,
                const fem::DofWeights& probe_vertical);
  /// Probe displacement (m, up positive) under a unit downward force at (x, y) on the deck.
  double at(double x, double y) const;
  const fem::Model& model() const { return sampler_.model(); }
  const fem::Deck& deck() const { return sampler_.deck(); }

 private:
  fem::DeckSampler sampler_;  ///< the deck's beams, their interpolation made once
  Eigen::VectorXd y_full_;    ///< T K^-1 T^T w_probe
};

/// Static probe deflection (m) with the vehicles at their positions at each time.
std::vector<double> quasi_static_history(const InfluenceLine& line,
                                         const std::vector<VehicleInstance>& vehicles,
                                         const std::vector<double>& times_s);

}  // namespace vbi::coupling
