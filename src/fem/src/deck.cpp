#include "vbi/fem/deck.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "vbi/core/error.h"

namespace vbi::fem {

namespace {

struct LinePoint {
  int beam = -1;
  double xi = 0.0;
  std::size_t index = 0;  ///< of the beam within the line
};

// The beam of a line under global X (lines run along +X, end to end).
LinePoint locate_on_line(const Model& model, const DeckLine& line, double x) {
  const auto& beams = line.beams;
  auto x_of = [&](int b, bool end) {
    return model.nodes[end ? model.beams[b].node_j : model.beams[b].node_i].position.x();
  };
  // First beam whose end is at or beyond x.
  auto it = std::lower_bound(beams.begin(), beams.end(), x,
                             [&](int b, double value) { return x_of(b, true) < value; });
  if (it == beams.end()) it = std::prev(beams.end());
  int b = *it;
  double x0 = beam_point(model, b, 0.0).x(), x1 = beam_point(model, b, 1.0).x();
  double xi = std::clamp((x - x0) / (x1 - x0), 0.0, 1.0);
  return {b, xi, static_cast<std::size_t>(it - beams.begin())};
}

void add_scaled(DofWeights& out, const DofWeights& in, double scale) {
  if (scale == 0.0) return;
  out.reserve(out.size() + in.size());
  for (const auto& [dof, w] : in) out.emplace_back(dof, w * scale);
}

/// The lines a point at lateral position y is interpolated from (deck_lines_at), without
/// allocating (deck_point_weights runs in the time loop): their count, 1 or 2, and indices.
int lines_around(const Deck& deck, double y, std::size_t at[2]) {
  const auto& lines = deck.lines;
  std::size_t hi = 0;
  while (hi < lines.size() && lines[hi].y < y) ++hi;
  if (lines.size() == 1 || hi == 0) {
    at[0] = 0;
    return 1;
  }
  if (hi == lines.size()) {
    at[0] = lines.size() - 1;
    return 1;
  }
  at[0] = hi - 1;
  at[1] = hi;
  return 2;
}

/// deck_point_weights with the interpolation of a line's beam given by `interpolate(line
/// index, point)`: one body for the plain function and DeckSampler.
template <class Interpolate>
DeckPointWeights weights_at(const Model& model, const Deck& deck, double x, double y,
                            const Interpolate& interpolate) {
  DeckPointWeights out;
  if (deck.lines.empty() || x < deck.x_start || x > deck.x_end) return out;
  out.on_deck = true;
  const auto& lines = deck.lines;
  auto add_line = [&](std::size_t l, double weight, double eccentricity) {
    LinePoint p = locate_on_line(model, lines[l], x);
    PointInterpolation pi = interpolate(l, p);
    add_scaled(out.vertical, pi.component[kUz], weight);
    // A small twist rx lifts points to the left (+y) of the line: w = w_line + e rx.
    add_scaled(out.vertical, pi.component[kRx], weight * eccentricity);
    add_scaled(out.lateral, pi.component[kUy], weight);
  };
  // Lateral interpolation between the two lines around y; rigid cross-section beyond.
  std::size_t at[2];
  if (lines_around(deck, y, at) == 1) {
    add_line(at[0], 1.0, y - lines[at[0]].y);
  } else {
    const DeckLine& a = lines[at[0]];
    const DeckLine& b = lines[at[1]];
    double t = (y - a.y) / (b.y - a.y);
    add_line(at[0], 1.0 - t, 0.0);
    add_line(at[1], t, 0.0);
  }
  return out;
}

}  // namespace

std::vector<std::size_t> deck_lines_at(const Deck& deck, double y) {
  if (deck.lines.empty()) return {};
  std::size_t at[2];
  const int n = lines_around(deck, y, at);
  return {at, at + n};
}

std::vector<int> deck_dofs(const Model& model, const Deck& deck, const std::vector<double>& y) {
  std::vector<bool> used(deck.lines.size(), false);
  for (double yi : y)
    for (std::size_t l : deck_lines_at(deck, yi)) used[l] = true;
  std::vector<int> dofs;
  for (std::size_t l = 0; l < deck.lines.size(); ++l) {
    if (!used[l]) continue;
    for (int b : deck.lines[l].beams)
      for (int node : {model.beams[static_cast<std::size_t>(b)].node_i,
                       model.beams[static_cast<std::size_t>(b)].node_j})
        for (int k = 0; k < kDofsPerNode; ++k) dofs.push_back(kDofsPerNode * node + k);
  }
  std::sort(dofs.begin(), dofs.end());
  dofs.erase(std::unique(dofs.begin(), dofs.end()), dofs.end());
  return dofs;
}

DeckPointWeights deck_point_weights(const Model& model, const Deck& deck, double x, double y) {
  return weights_at(model, deck, x, y, [&](std::size_t, const LinePoint& p) {
    return beam_point_interpolation(model, p.beam, p.xi);
  });
}

DeckSampler::DeckSampler(const Model& model, const Deck& deck) : model_(&model), deck_(&deck) {
  for (const auto& line : deck.lines) {
    std::vector<BeamInterpolator> beams;
    beams.reserve(line.beams.size());
    for (int b : line.beams) beams.emplace_back(model, b);
    lines_.push_back(std::move(beams));
  }
}

DeckPointWeights DeckSampler::weights(double x, double y) const {
  return weights_at(*model_, *deck_, x, y,
                    [&](std::size_t l, const LinePoint& p) { return lines_[l][p.index].at(p.xi); });
}

DeckInterval deck_point_interval(const Model& model, const Deck& deck, double x, double y) {
  DeckInterval out{deck.x_start, deck.x_end};
  const auto& lines = deck.lines;
  std::size_t hi = 0;
  while (hi < lines.size() && lines[hi].y < y) ++hi;
  auto clip = [&](const DeckLine& line) {
    LinePoint p = locate_on_line(model, line, x);
    out.x_lo = std::max(out.x_lo, beam_point(model, p.beam, 0.0).x());
    out.x_hi = std::min(out.x_hi, beam_point(model, p.beam, 1.0).x());
  };
  // The same choice of lines as deck_point_weights.
  if (lines.size() == 1 || hi == 0 || hi == lines.size()) {
    clip(hi == lines.size() ? lines.back() : lines.front());
  } else {
    clip(lines[hi - 1]);
    clip(lines[hi]);
  }
  return out;
}

void validate_deck(const Model& model, const Deck& deck) {
  if (deck.lines.empty()) throw InputError({}, "deck", "the deck has no longitudinal lines");
  if (!(deck.x_end > deck.x_start))
    throw InputError(
        {}, "deck",
        fmt::format("deck ends at x = {} m, before its start {} m", deck.x_end, deck.x_start));
  for (std::size_t l = 0; l < deck.lines.size(); ++l) {
    const auto& line = deck.lines[l];
    auto where = fmt::format("deck.lines[{}]", l);
    if (l > 0 && !(line.y > deck.lines[l - 1].y))
      throw InputError({}, where, "deck lines must be in ascending y");
    if (line.beams.empty()) throw InputError({}, where, "a deck line needs at least one beam");
    for (std::size_t k = 0; k < line.beams.size(); ++k) {
      int b = line.beams[k];
      if (b < 0 || b >= static_cast<int>(model.beams.size()))
        throw InputError({}, where, fmt::format("beam index {} out of range", b));
      const Beam& beam = model.beams[b];
      if (!(model.nodes[beam.node_j].position.x() > model.nodes[beam.node_i].position.x()))
        throw InputError({}, where, fmt::format("beam {} does not run along +X", b));
      if (k > 0 && model.beams[line.beams[k - 1]].node_j != beam.node_i)
        throw InputError({}, where,
                         fmt::format("beams {} and {} are not end to end", line.beams[k - 1], b));
    }
  }
}

}  // namespace vbi::fem
