#include "vbi/simulation/outputs.h"

#include <fmt/format.h>

namespace vbi::simulation {

using nlohmann::json;

void print_summary_table(const json& summary) {
  bool study = summary.contains("baseline");
  fmt::print("{:<34} {:<18} {:>12} {:>12} {:>14} {:>8}", "case", "probe", "w_min [mm]",
             "|v|max [m/s]", "|a|max [m/s^2]", "DAF");
  if (study) fmt::print(" {:>20}", "reduction w/v/a [%]");
  fmt::print("\n");
  for (const auto& c : summary.at("cases")) {
    for (const auto& [probe, m] : c.at("probes").items()) {
      double daf = m.at("daf").is_number() ? m.at("daf").get<double>() : 0.0;
      fmt::print("{:<34} {:<18} {:>12.3f} {:>12.4f} {:>14.3f} {:>8.3f}",
                 c.at("name").get<std::string>(), probe,
                 1e3 * m.at("deflection_min_m").get<double>(),
                 m.at("velocity_absmax_m_s").get<double>(),
                 m.at("acceleration_absmax_m_s2").get<double>(), daf);
      if (study && c.contains("reduction_vs_baseline_percent") &&
          c["reduction_vs_baseline_percent"].contains(probe)) {
        const auto& r = c["reduction_vs_baseline_percent"][probe];
        fmt::print(" {:>6.1f}/{:>5.1f}/{:>5.1f}", r.at("deflection").get<double>(),
                   r.at("velocity").get<double>(), r.at("acceleration").get<double>());
      }
      fmt::print("\n");
    }
    for (const auto& v : c.at("vehicles"))
      if (v.at("contact_losses").get<int>() > 0)
        fmt::print("{:<34} {} lost contact {} times\n", "", v.at("name").get<std::string>(),
                   v.at("contact_losses").get<int>());
  }
}

}  // namespace vbi::simulation
