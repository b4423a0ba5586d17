#pragma once
// Numbers the report derives from the results for more than one section: the ranking
// of the schemes (by vbi and by the paper), the vehicle's timeline on the deck, the
// acceleration spectra, and what each case adds to the baseline's model.
#include <optional>
#include <string>
#include <vector>

#include "results.h"
#include "vbi/report/svg_plot.h"

namespace vbi::report {

/// A scheme scored by its best case: the mean of the three reductions at the probe.
struct RankEntry {
  const Scheme* scheme = nullptr;
  std::string best_case;
  double best_mean = 0;                 ///< percent
  double scheme_mean = 0;               ///< mean over the scheme's cases, percent
  std::vector<double> best_reductions;  ///< deflection, acceleration, velocity (kQuantities order)
};

/// vbi's ranking, best first; schemes without all three reductions are left out.
std::vector<RankEntry> rank_schemes(const Results& r);
/// The same ranking from the paper's peaks (paper_reference.cases); empty without them.
std::vector<RankEntry> rank_schemes_by_paper(const Results& r);
/// The paper's reduction of case `name` for quantity q, against the paper's baseline.
std::optional<double> paper_reduction(const Results& r, const std::string& name, const Quantity& q);

/// Where the first vehicle of a case is on the time axis: span boundaries as markers,
/// and the window in which it crosses the span holding the compared probe.
struct Timeline {
  std::vector<VerticalMarker> markers;
  double zoom_from_s = 0, zoom_to_s = 0;  ///< empty window (equal) when unknown
  std::string zoom_text;                  ///< "truck on span 2 (148 m)" or ""
};
Timeline timeline(const Results& r, const Case& c);

/// Global X of the span boundaries of a case's deck (model.deck_x_m and the figures
/// "span 1", "span 2", ...): deck start, the piers, deck end. Empty when not recorded.
std::vector<double> span_edges(const Case& c);

/// One-sided PSD of a uniformly sampled signal by Welch's method (Hann windows of
/// `segment_s` with 50 % overlap; Welch 1967), in (units)^2/Hz against Hz.
struct Spectrum {
  std::vector<double> f_hz, psd;
};
Spectrum welch_psd(const std::vector<double>& t, const std::vector<double>& y, double segment_s);

/// What a case adds to the baseline's model, in short HTML: mass change and the stiffness
/// of new or changed section groups (EA, EI_y, mass per length).
struct ModelChange {
  std::optional<double> added_mass_kg;  ///< case total mass - baseline total mass
  std::optional<double> mass_ratio;     ///< case / baseline
  std::string stiffness_html;           ///< "" when nothing changed
};
ModelChange model_change(const Case& base, const Case& c);

}  // namespace vbi::report
