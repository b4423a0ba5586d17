#include "vbi/coupling/quasi_static.h"

#include "vbi/linsolve/cholmod_factor.h"

namespace vbi::coupling {

InfluenceLine::InfluenceLine(const fem::Model& model, const fem::AssembledModel& system,
                             const fem::Deck& deck, const fem::DofWeights& probe_vertical)
    : deck_(model, deck) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(system.full_size());
  for (const auto& [dof, weight] : probe_vertical) w[dof] += weight;
  linsolve::CholmodFactor factor;
  factor.factor(system.K);
  Eigen::VectorXd rhs = system.T.transpose() * w;
  y_full_ = system.T * factor.solve(rhs);
}

double InfluenceLine::at(double x, double y) const {
  fem::DeckPointWeights w = deck_.weights(x, y);
  // A unit downward force at the point does -w^T y of work on the probe's field.
  return -fem::apply(w.vertical, y_full_);
}

std::vector<double> quasi_static_history(const InfluenceLine& line,
                                         const std::vector<VehicleInstance>& vehicles,
                                         const std::vector<double>& times_s) {
  std::vector<double> out;
  out.reserve(times_s.size());
  for (double t : times_s) {
    double w = 0.0;
    for (const auto& v : vehicles) {
      // Static tyre loads re-balanced by the longitudinal inertia (docs/vehicle-motion.md).
      const double a = v.acceleration_at(t);
      for (std::size_t k = 0; k < v.model.tyres.size(); ++k) {
        const double shift =
            k < v.assembled.load_transfer.size() ? a * v.assembled.load_transfer[k] : 0.0;
        w += (v.assembled.static_load[k] + shift) * line.at(v.tyre_x(k, t), v.tyre_y(k));
      }
    }
    out.push_back(w);
  }
  return out;
}

}  // namespace vbi::coupling
