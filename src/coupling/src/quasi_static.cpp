#include "vbi/coupling/quasi_static.h"

#include "cubic_fit.h"
#include "vbi/linsolve/cholmod_factor.h"

namespace vbi::coupling {

InfluenceLine::InfluenceLine(const fem::Model& model, const fem::AssembledModel& system,
                             const fem::Deck& deck, const fem::DofWeights& probe_vertical)
    : sampler_(model, deck) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(system.full_size());
  for (const auto& [dof, weight] : probe_vertical) w[dof] += weight;
  linsolve::CholmodFactor factor;
  factor.factor(system.K);
  Eigen::VectorXd rhs = system.T.transpose() * w;
  y_full_ = system.T * factor.solve(rhs);
}

double InfluenceLine::at(double x, double y) const {
  fem::DeckPointWeights w = sampler_.weights(x, y);
  // A unit downward force at the point does -w^T y of work on the probe's field.
  return -fem::apply(w.vertical, y_full_);
}

namespace {

// The influence line along one tyre's path (fixed y): on a deck interval it is one cubic in
// s (cubic_fit.h), fitted from four samples when the tyre enters the interval and then
// evaluated by Horner's rule, instead of the beam interpolation at every time sample (a
// crossing sampled every 2 cm has tens of samples per interval).
class PathInfluence {
 public:
  PathInfluence(const InfluenceLine& line, const fem::Model& model, const fem::Deck& deck, double y)
      : line_(line), model_(model), deck_(deck), y_(y) {}
  double at(double x) {
    if (!(x >= lo_ && x <= hi_)) locate(x);
    if (!(hi_ > lo_)) return line_.at(x, y_);  // off the interval's flexible part: direct
    const double s = (x - lo_) / (hi_ - lo_);
    return c_[0] + s * (c_[1] + s * (c_[2] + s * c_[3]));
  }

 private:
  void locate(double x) {
    lo_ = 1.0;
    hi_ = 0.0;  // empty: evaluate directly
    if (x < deck_.x_start || x > deck_.x_end) return;
    const fem::DeckInterval d = fem::deck_point_interval(model_, deck_, x, y_);
    if (!(d.x_hi > d.x_lo && x >= d.x_lo && x <= d.x_hi)) return;
    const Eigen::Matrix4d& to_monomial = cubic_fit::to_monomial();
    for (double& c : c_) c = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double value = line_.at(d.x_lo + cubic_fit::kSamples[k] * (d.x_hi - d.x_lo), y_);
      for (int p = 0; p < 4; ++p) c_[p] += value * to_monomial(k, p);
    }
    lo_ = d.x_lo;
    hi_ = d.x_hi;
  }
  const InfluenceLine& line_;
  const fem::Model& model_;
  const fem::Deck& deck_;
  double y_;
  double lo_ = 1.0, hi_ = 0.0;
  double c_[4] = {0, 0, 0, 0};
};

}  // namespace

std::vector<double> quasi_static_history(const InfluenceLine& line,
                                         const std::vector<VehicleInstance>& vehicles,
                                         const std::vector<double>& times_s) {
  std::vector<double> out;
  out.reserve(times_s.size());
  std::vector<std::vector<PathInfluence>> paths;
  for (const auto& v : vehicles) {
    paths.emplace_back();
    for (std::size_t k = 0; k < v.model.tyres.size(); ++k)
      paths.back().emplace_back(line, line.model(), line.deck(), v.tyre_y(k));
  }
  for (double t : times_s) {
    double w = 0.0;
    for (std::size_t j = 0; j < vehicles.size(); ++j) {
      const auto& v = vehicles[j];
      // Static tyre loads re-balanced by the longitudinal inertia (docs/vehicle-motion.md).
      const double a = v.acceleration_at(t);
      for (std::size_t k = 0; k < v.model.tyres.size(); ++k) {
        const double shift =
            k < v.assembled.load_transfer.size() ? a * v.assembled.load_transfer[k] : 0.0;
        w += (v.assembled.static_load[k] + shift) * paths[j][k].at(v.tyre_x(k, t));
      }
    }
    out.push_back(w);
  }
  return out;
}

}  // namespace vbi::coupling
