#pragma once
// The driving surface of a bridge: longitudinal lines of beam elements (a
// single spine, or the longitudinal members of a deck grillage) at fixed lateral
// positions. Wheels, probes and the drawn slab locate points on it.
#include <cmath>
#include <string>
#include <vector>

#include "vbi/fem/interpolation.h"
#include "vbi/fem/model.h"

namespace vbi::fem {

struct DeckLine {
  double y = 0.0;          ///< m, lateral position (global Y)
  std::vector<int> beams;  ///< beam indices ordered along +X, end to end
};

struct Deck {
  std::vector<DeckLine> lines;    ///< ascending y; at least one
  double x_start = 0.0;           ///< m, global X where the deck begins
  double x_end = 0.0;             ///< m, global X where it ends
  double width = 0.0;             ///< m, carriageway width (drawing; lanes must lie within)
  double surface_z_offset = 0.0;  ///< m, road surface above the deck line nodes (drawing)

  /// True when a vehicle centreline at lateral position y (m) lies within the carriageway;
  /// a deck without a width (0) holds every y.
  bool carries(double y) const { return width <= 0 || std::abs(y) <= 0.5 * width + 1e-9; }
};

/// Weights of the deck's vertical (Z) and lateral (Y) displacement at (x, y).
/// Between two lines the weights interpolate linearly in y; outside the outermost
/// line (or with a single line) the cross-section is taken as rigid: w = w_line + e * rx.
/// Along a line, the element's own shape functions are used. Off the deck
/// (x outside [x_start, x_end]) both weight lists are empty.
struct DeckPointWeights {
  DofWeights vertical;
  DofWeights lateral;
  bool on_deck = false;
};
DeckPointWeights deck_point_weights(const Model& model, const Deck& deck, double x, double y);

/// The deck lines (indices) deck_point_weights(model, deck, x, y) interpolates from at any
/// x: the two around y, or the nearest outer (or only) line.
std::vector<std::size_t> deck_lines_at(const Deck& deck, double y);

/// The full DOFs (ascending) of the nodes of the deck lines that points at the lateral
/// positions `y` are interpolated from: every DOF deck_point_weights gives them weight on.
std::vector<int> deck_dofs(const Model& model, const Deck& deck, const std::vector<double>& y);

/// deck_point_weights at many points of one deck (influence lines sample a crossing every
/// few cm): each deck beam's BeamInterpolator is made once. weights(x, y) equals
/// deck_point_weights(model, deck, x, y) bit for bit. Refers to model and deck, which
/// must outlive it.
class DeckSampler {
 public:
  DeckSampler(const Model& model, const Deck& deck);
  DeckPointWeights weights(double x, double y) const;
  const Model& model() const { return *model_; }
  const Deck& deck() const { return *deck_; }

 private:
  const Model* model_;
  const Deck* deck_;
  std::vector<std::vector<BeamInterpolator>> lines_;  ///< per deck line, per beam
};

/// The interval [x_lo, x_hi] (m) around x over which deck_point_weights(x', y) keeps
/// the same beams, so that its weights are one cubic polynomial in x' (the Hermite
/// shape functions of those beams). x must lie on the deck.
struct DeckInterval {
  double x_lo = 0.0, x_hi = 0.0;
};
DeckInterval deck_point_interval(const Model& model, const Deck& deck, double x, double y);

/// Checks that lines are ordered, their beams exist, are contiguous and run along +X.
/// Throws vbi::InputError.
void validate_deck(const Model& model, const Deck& deck);

}  // namespace vbi::fem
