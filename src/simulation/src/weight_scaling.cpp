#include "vbi/simulation/weight_scaling.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace vbi::simulation::comparison {

namespace {

// The vehicle's weight (N): its bodies under gravity, or a moving force's loads.
double weight_N(const vehicle::VehicleModel& m) {
  double w = 0;
  if (m.moving_force) {
    for (double p : m.constant_load) w += p;
  } else {
    for (const auto& b : m.bodies) w += b.mass * vehicle::kGravity;
  }
  return w;
}

bool same_bridge(const CaseOutcome& a, const CaseOutcome& b) {
  // The scene file does not tell (a case's `set` overlay names the study file): the bridge
  // type, the model size and the first ten frequencies do.
  if (a.spec->bridge_type != b.spec->bridge_type ||
      a.spec->bridge->model.nodes.size() != b.spec->bridge->model.nodes.size())
    return false;
  const auto& fa = a.prepared->modes().frequency_hz;
  const auto& fb = b.prepared->modes().frequency_hz;
  const Eigen::Index n = std::min<Eigen::Index>({10, fa.size(), fb.size()});
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::abs(fa[i] - fb[i]) > 1e-9 * std::abs(fa[i])) return false;
  return n > 0;
}

}  // namespace

std::optional<nlohmann::json> truck_weight_scaling(const StudySpec& study,
                                                   const std::vector<CaseOutcome>& outcomes,
                                                   const std::string& probe) {
  const CaseOutcome* base = nullptr;
  for (const auto& c : outcomes)
    if (c.spec->name == study.baseline) base = &c;
  if (!study.is_study || base == nullptr) return std::nullopt;
  struct Row {
    std::string name, vehicle;
    double weight, w, v, a;
    bool moving_force;
  };
  std::vector<Row> rows;
  for (const auto& c : outcomes) {
    if (c.spec->vehicles.size() != 1 || c.realisations.empty() || !same_bridge(c, *base)) continue;
    const auto& r = c.realisations.front();
    auto p = r.probes.find(probe);
    if (p == r.probes.end()) continue;
    const auto& v = c.spec->vehicles.front();
    rows.push_back({c.spec->name, v.preset.empty() ? v.model.name : v.preset, weight_N(v.model),
                    p->second.deflection_min_m, p->second.velocity_absmax_m_s,
                    p->second.acceleration_absmax_m_s2, v.model.moving_force});
  }
  std::sort(rows.begin(), rows.end(),
            [](const Row& x, const Row& y) { return x.weight < y.weight; });
  if (rows.size() < 2 || !(rows.back().weight > rows.front().weight * 1.001)) return std::nullopt;

  nlohmann::json out;
  out["probe"] = probe;
  out["rows"] = nlohmann::json::array();
  for (const auto& r : rows)
    out["rows"].push_back({{"case", r.name},
                           {"vehicle", r.vehicle},
                           {"weight_kN", r.weight / 1e3},
                           {"deflection_min_m", r.w},
                           {"velocity_absmax_m_s", r.v},
                           {"acceleration_absmax_m_s2", r.a}});
  const Row& lo = rows.front();
  const Row& hi = rows.back();
  const double weight_ratio = hi.weight / lo.weight;
  // Response ~ weight^n: n = 1 is linear scaling.
  auto exponent = [&](double a, double b) { return std::log(b / a) / std::log(weight_ratio); };
  std::string s = fmt::format(
      "At {} the {:.0f} kN truck ({}) deflects {:.3f} mm and the {:.0f} kN truck ({}) {:.3f} mm: "
      "a ratio of {:.3f} for a weight ratio of {:.3f} (deflection ~ weight^{:.2f}; velocity "
      "~ weight^{:.2f}, acceleration ~ weight^{:.2f}).",
      probe, hi.weight / 1e3, hi.vehicle, 1e3 * hi.w, lo.weight / 1e3, lo.vehicle, 1e3 * lo.w,
      hi.w / lo.w, weight_ratio, exponent(lo.w, hi.w), exponent(lo.v, hi.v), exponent(lo.a, hi.a));
  // Vehicles with suspensions differ in more than weight; only the deflection, mostly
  // quasi-static, follows the weight alone (the velocity and acceleration peaks depend on
  // the vehicles' frequencies against the bridge's). Moving forces differ in weight only.
  if (!(lo.moving_force && hi.moving_force))
    s += " The two vehicles differ in more than weight (suspension, axle layout), so the "
         "velocity and acceleration exponents mix weight with their dynamics; the deflection is "
         "the response that scales with weight.";
  auto pv = study.paper_values.find(study.baseline);
  if (pv != study.paper_values.end() && pv->second.deflection_min_m < 0 && lo.w < 0 && hi.w < 0) {
    const double paper = pv->second.deflection_min_m;
    out["paper_deflection_min_m"] = paper;
    // Linear in weight through each computed point: the weight that would give the paper's value.
    const double w_star_lo = lo.weight * paper / lo.w, w_star_hi = hi.weight * paper / hi.w;
    const double closed = (hi.w - lo.w) / (paper - lo.w);
    s += fmt::format(
        " Scaled linearly in weight, the paper's {:.3f} mm needs a truck of {:.0f} kN (from the "
        "{:.0f} kN run) or {:.0f} kN (from the {:.0f} kN run);",
        1e3 * paper, w_star_lo / 1e3, lo.weight / 1e3, w_star_hi / 1e3, hi.weight / 1e3);
    if (std::abs(hi.w) >= std::abs(paper))
      s += fmt::format(
          " the heavier truck already exceeds the paper by {:.3f} mm, so a truck weight between "
          "the two explains the whole gap.",
          1e3 * std::abs(hi.w - paper));
    else
      s += fmt::format(
          " the heavier truck closes {:.0f} % of the {:.3f} mm gap from the lighter one; the "
          "{:.3f} mm that remain ({:.0f} % of the paper's value) would take a truck {:.0f} % "
          "heavier than the {:.0f} kN one.",
          100.0 * closed, 1e3 * std::abs(paper - lo.w), 1e3 * std::abs(paper - hi.w),
          100.0 * std::abs((paper - hi.w) / paper), 100.0 * (w_star_hi / hi.weight - 1.0),
          hi.weight / 1e3);
  }
  out["explanation"] = s;
  return out;
}

}  // namespace vbi::simulation::comparison
