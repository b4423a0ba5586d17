#pragma once
// The report's sections. Each returns its HTML body (empty: the section is left out);
// write_report wraps it with its id and heading. Grouped by concern:
//   sections_model.cpp     what was modelled: overview, bridge, vehicle, road, modes
//   sections_response.cpp  what it did: peaks, ranking, histories, spectra, Monte Carlo, paper
//   sections_summary.cpp   the one-minute summary and the comfort verdicts
//   sections_envelopes.cpp  extremes along the deck per scheme
//   media.cpp              stills and animations
#include <string>

#include "results.h"

namespace vbi::report {

// sections_model.cpp
std::string section_overview(Results& r);
std::string section_model(Results& r);
std::string section_vehicle(Results& r);
std::string section_road(Results& r);
std::string section_modal(Results& r);
std::string section_mode_shapes(Results& r);

// sections_response.cpp
std::string section_ranking(Results& r);
std::string section_maxima(Results& r);
std::string section_scheme(Results& r, const Scheme& s);
std::string section_histories(Results& r);
std::string section_monte_carlo(Results& r);
std::string section_acceleration_bands(Results& r);
std::string section_paper(Results& r);
std::string section_vehicle_responses(Results& r);
std::string section_spectra(Results& r);

// sections_envelopes.cpp
std::string section_envelopes(Results& r);

// sections_summary.cpp
std::string section_summary(Results& r);
std::string section_comfort(Results& r);

// media.cpp
std::string section_media(Results& r);

// sections_sweep.cpp: DAF and peak acceleration against speed (a [sweep] study)
std::string section_sweep(Results& r);

}  // namespace vbi::report
