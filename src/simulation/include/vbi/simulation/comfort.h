#pragma once
// Comfort of the people on and over the bridge, from a case's time histories:
//  - the driver: ISO 2631-1:1997 frequency-weighted RMS, MTVV and VDV of the vehicle
//    body's vertical acceleration, against the standard's comfort reactions (Annex C);
//  - people on the deck: peak and largest 1 s running RMS of the vertical acceleration
//    at each probe, against EN 1990:2002 Annex A2 (A2.4.3.2) and the Setra (2006)
//    footbridge comfort ranges.
#include <complex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vbi/simulation/run_case.h"

namespace vbi::simulation::comfort {

/// ISO 2631-1 Table 3 weightings used here: W_k (vertical, z, seated/standing/lying)
/// and W_d (horizontal, x and y).
enum class Weighting { kWk, kWd };

/// The complex weighting H(j 2 pi f) of ISO 2631-1 Annex A (band limiting x a-v
/// transition x upward step); |H| reproduces Table 3. f_hz >= 0.
std::complex<double> weighting_response(Weighting w, double f_hz);

/// `a` (uniformly sampled every dt_s seconds) filtered by the weighting, applied in the
/// frequency domain (zero-padded FFT, so no wrap-around) with the complex response.
std::vector<double> weigh(Weighting w, const std::vector<double>& a, double dt_s);

/// The standard's exposure values of a (weighted) acceleration history.
struct Exposure {
  double rms_m_s2 = 0;      ///< a_w, ISO 2631-1 Eq. (1)
  double vdv_m_s175 = 0;    ///< fourth-power vibration dose value, Eq. (5), m/s^1.75
  double mtvv_m_s2 = 0;     ///< maximum transient vibration value, 1 s running RMS, Eq. (3)
  double peak_m_s2 = 0;     ///< largest |a|
  double crest_factor = 0;  ///< peak / rms (> 9: the basic method may underestimate, 6.2.1)
  double duration_s = 0;    ///< length of the record
};
Exposure exposure(const std::vector<double>& a, double dt_s);

/// Largest running RMS over windows of `window_s` (the last window may be shorter
/// than the record only when the record is).
double max_running_rms(const std::vector<double>& a, double dt_s, double window_s);

/// ISO 2631-1 Annex C.2.3 reactions for a_w (the ranges overlap: every matching one,
/// mildest first) and a severity 0 (not uncomfortable) .. 5 (extremely uncomfortable):
/// the index of the most severe matching range.
struct Reaction {
  std::string text;
  int severity = 0;
};
Reaction iso2631_reaction(double aw_m_s2);

/// Setra (2006) vertical comfort range 1..4 for a deck acceleration peak.
int setra_vertical_range(double peak_m_s2);

/// The summary.json "comfort" object of one case: "driver" (one entry per vehicle with
/// a body acceleration channel) and "deck" (one entry per probe). Null when the history
/// has fewer than 64 rows or no time column.
nlohmann::json comfort_json(const History& history);

}  // namespace vbi::simulation::comfort
