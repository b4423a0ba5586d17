#include "vbi/report/report.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "html.h"
#include "sections.h"
#include "vbi/core/atomic_file.h"
#include "vbi/core/data_paths.h"
#include "vbi/core/error.h"

namespace vbi::report {

namespace fs = std::filesystem;

namespace {

std::string section_notes(const Results& r) {
  if (r.notes.empty()) return {};
  std::string h = "<ul>";
  for (const auto& n : r.notes) h += "<li>" + esc(n) + "</li>";
  return h + "</ul>\n";
}

/// styles/report.css from the data root (vbi/core/data_paths.h), inlined so that the
/// report stays one file that opens offline.
std::string stylesheet() {
  const fs::path p = data_file("styles/report.css");
  std::ifstream in(p, std::ios::binary);
  if (!in) throw Error(fmt::format("cannot read the report stylesheet {}", p.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void write_report(const fs::path& results_dir) {
  Results r = load_results(results_dir);
  const bool study = r.is_study();
  const std::string title =
      r.root["title"].string().value_or(study ? "Reinforcement study" : r.cases.front().label);

  struct Section {
    std::string id, heading, body;
  };
  std::vector<Section> sections;
  auto add = [&](std::string id, std::string heading, std::string body) {
    if (!body.empty()) sections.push_back({std::move(id), std::move(heading), std::move(body)});
  };
  // What a stakeholder reads first; the summary is built first but placed before the
  // contents (the results contract requires <section id="summary"> there).
  const std::string summary = section_summary(r);
  if (study && !r.schemes.empty()) add("ranking", "Ranking of the schemes", section_ranking(r));
  add("sweep", "Responses against speed", section_sweep(r));
  add("paper-comparison", "Against the paper", section_paper(r));
  add("comfort", "Comfort", section_comfort(r));
  if (study) {
    for (const auto& s : r.schemes) add("scheme-" + slug(s.name), s.label, section_scheme(r, s));
  } else {
    add("histories", "Time histories", section_histories(r));
  }
  add("envelopes", "Envelopes along the deck", section_envelopes(r));
  add("spectra", "Acceleration spectra", section_spectra(r));
  add("acceleration-bands", "Acceleration by frequency band", section_acceleration_bands(r));
  add("monte-carlo", "Monte Carlo over road roughness", section_monte_carlo(r));
  add("maxima", "Peak responses at every probe", section_maxima(r));
  add("vehicle-responses", "Vehicle responses and contact losses", section_vehicle_responses(r));
  add("overview", "Cases and inputs", section_overview(r));
  add("model", "The bridge model", section_model(r));
  add("vehicle", "The vehicle", section_vehicle(r));
  add("road", "The road", section_road(r));
  add("modal", "Modal frequencies", section_modal(r));
  add("mode-shapes", "Mode shapes", section_mode_shapes(r));
  add("media", "Stills and animation", section_media(r));
  add("input-notes", "Notes on the inputs", section_notes(r));

  std::string html;
  html.reserve(1 << 20);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + esc(title) + "</title>\n<style>\n" + stylesheet() + "</style>\n";
  html += "</head>\n<body>\n<header>\n<h1>" + esc(title) + "</h1>\n";
  html += fmt::format(
      "<p class=\"byline\">Vehicle-bridge interaction results from <code>{}</code>{}.</p>\n",
      esc(r.root["scene"].text().empty() ? "(scene not recorded)" : r.root["scene"].text()),
      r.root["vbi_version"].exists() ? ", computed by vbi " + esc(r.root["vbi_version"].text())
                                     : std::string());
  html += "</header>\n";
  html += "<section id=\"summary\">\n<h2>Summary</h2>\n" + summary + "</section>\n";
  html += "<nav aria-label=\"Contents\"><strong>Contents</strong><ol>\n";
  for (const auto& s : sections)
    html += fmt::format("<li><a href=\"#{}\">{}</a></li>\n", s.id, esc(s.heading));
  html += "</ol></nav>\n<main>\n";
  for (const auto& s : sections)
    html += fmt::format("<section id=\"{}\">\n<h2>{}</h2>\n{}</section>\n", s.id, esc(s.heading),
                        s.body);
  html +=
      "</main>\n<footer>Written by <code>vbi report</code> from the files in the results "
      "folder; rebuild it with <code>vbi report DIR</code>.</footer>\n</body>\n</html>\n";
  write_file_atomic(results_dir / "report.html", html);
}

}  // namespace vbi::report
