#pragma once
// How much a case will cost before any of it is solved, so that a slip such as
// `speed_m_s = 1e-6` (1.2e11 time steps) is refused with a message instead of running
// until memory runs out. The estimate counts DOF-steps: time steps x realisations x
// (bridge + vehicle DOFs), plus every value stored (history cells, frame coordinates).
#include "vbi/simulation/case_spec.h"

namespace vbi::simulation {

struct WorkEstimate {
  double steps = 0;          ///< time steps of one realisation
  double dofs = 0;           ///< bridge DOFs (modes or FE DOFs) + vehicle DOFs
  double stored = 0;         ///< history cells + frame coordinates of the primary realisation
  double total = 0;          ///< steps x realisations x dofs + stored (DOF-steps)
  bool lower_bound = false;  ///< true before the modal analysis (the real figure is larger)
};

/// From the scene alone: exact where the scene fixes it (dt_s, vehicle DOFs), a lower
/// bound otherwise. An automatic dt is 1 / (steps_per_period x f), f the highest
/// retained bridge or vehicle frequency; before the modal analysis f is bounded below
/// by the vehicles' highest frequency on a rigid deck (moving forces: no bound, one
/// step; the check after the modal analysis then has the real figure).
WorkEstimate estimate_work(const CaseSpec& spec);

/// Once the step count and the bridge's DOFs are known (after the modal analysis).
WorkEstimate estimate_work(const CaseSpec& spec, double steps, int bridge_dofs);

/// Time until the last tyre of the slowest vehicle leaves the deck, plus analysis.tail_s (s).
double crossing_time_s(const CaseSpec& spec);

/// Throws a located InputError when `e.total` exceeds `spec.analysis.max_work`, giving the
/// estimate and the key that raises the limit.
void check_work(const CaseSpec& spec, const WorkEstimate& e);

}  // namespace vbi::simulation
