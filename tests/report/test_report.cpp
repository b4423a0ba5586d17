// Whole reports of synthetic results folders: structure, plots, escaping, no network.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "html_check.h"
#include "synthetic_results.h"
#include "vbi/core/error.h"
#include "vbi/report/base64.h"
#include "vbi/report/report.h"

namespace vbi::report {
namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The HTML with every data: URI value removed (base64 may contain "//").
std::string without_data_uris(const std::string& html) {
  std::string out;
  std::size_t i = 0;
  while (true) {
    auto p = html.find("\"data:", i);
    if (p == std::string::npos) break;
    auto end = html.find('"', p + 1);
    out.append(html, i, p + 1 - i);
    out += "DATA";
    i = end == std::string::npos ? html.size() : end;
  }
  out.append(html, i, std::string::npos);
  return out;
}

class StudyReport : public ::testing::Test {
 protected:
  // One report for the whole suite, held by value (the fixture is built once per process).
  static void SetUpTestSuite() {
    dir_store() = testing::fixture_dir("study");
    testing::write_synthetic_results(dir_store());
    write_report(dir_store());
    html_store() = read_all(dir_store() / "report.html");
    dir_ = &dir_store();
    html_ = &html_store();
  }
  static fs::path& dir_store() {
    static fs::path d;
    return d;
  }
  static std::string& html_store() {
    static std::string h;
    return h;
  }
  static inline const fs::path* dir_ = nullptr;
  static inline const std::string* html_ = nullptr;
};

TEST_F(StudyReport, IsWellFormedHtml) {
  auto check = testing::check_html(*html_);
  for (const auto& e : check.errors) ADD_FAILURE() << e;
  EXPECT_EQ(html_->rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(check.tag_counts["html"], 1);
  EXPECT_EQ(check.tag_counts["body"], 1);
}

TEST_F(StudyReport, HasTheExpectedSections) {
  auto check = testing::check_html(*html_);
  for (const char* id : {"overview", "ranking", "model", "vehicle", "road", "modal", "maxima",
                         "scheme-longitudinal-beams", "scheme-deck", "acceleration-bands",
                         "monte-carlo", "paper-comparison", "vehicle-responses", "media",
                         "fig-road-profile", "fig-road-psd", "envelopes"})
    EXPECT_NE(std::find(check.ids.begin(), check.ids.end(), id), check.ids.end()) << id;
  EXPECT_EQ(std::find(check.ids.begin(), check.ids.end(), "histories"), check.ids.end());
}

TEST_F(StudyReport, HasExactlyOnePlotPerSchemeAndQuantity) {
  auto check = testing::check_html(*html_);
  std::map<std::pair<std::string, std::string>, int> plots;
  for (const auto& f : check.figures)
    if (f.count("data-scheme")) ++plots[{f.at("data-scheme"), f.at("data-quantity")}];
  EXPECT_EQ(plots.size(), 6u);
  for (const char* s : {"longitudinal-beams", "deck"})
    for (const char* q : {"deflection", "velocity", "acceleration"})
      EXPECT_EQ((plots[{s, q}]), 1) << s << " " << q;
}

TEST_F(StudyReport, EveryHistoryPlotShowsEachCaseOverTheBaseline) {
  // Each scheme figure is a grid of one panel (<svg>) per case of the scheme, each panel
  // the baseline (grey) behind the case: two polylines per panel.
  int figures = 0;
  for (auto p = html_->find("<figure"); p != std::string::npos; p = html_->find("<figure", p + 1)) {
    const auto tag_end = html_->find('>', p);
    if (html_->substr(p, tag_end - p).find("data-scheme=") == std::string::npos) continue;
    const std::string body = html_->substr(tag_end, html_->find("</figure>", p) - tag_end);
    auto count = [&](const std::string& what) {
      std::size_t n = 0;
      for (auto q = body.find(what); q != std::string::npos; q = body.find(what, q + 1)) ++n;
      return n;
    };
    EXPECT_EQ(count("<svg"), 2u);
    EXPECT_EQ(count("<polyline"), 4u);
    EXPECT_EQ(count("<polyline fill=\"none\" stroke=\"#9a9a9a\""), 2u) << "grey baseline";
    EXPECT_NE(body.find("time t (s)"), std::string::npos);
    // Span boundaries of the truck's crossing and peak rings are drawn.
    EXPECT_NE(body.find("span 2"), std::string::npos);
    EXPECT_GE(count("<circle"), 4u);
    // The paper's peaks are reference lines, labelled.
    EXPECT_NE(body.find("paper, "), std::string::npos);
    ++figures;
  }
  EXPECT_EQ(figures, 6);
}

TEST_F(StudyReport, EscapesTextFromTheResults) {
  EXPECT_EQ(html_->find("<script"), std::string::npos);
  EXPECT_NE(html_->find("Composite &lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; beams"),
            std::string::npos);
}

TEST_F(StudyReport, HasNoNetworkReferences) {
  const std::string text = without_data_uris(*html_);
  EXPECT_EQ(text.find("http:"), std::string::npos);
  EXPECT_EQ(text.find("https:"), std::string::npos);
  EXPECT_EQ(text.find("//"), std::string::npos);
  // Stills are embedded as thumbnails, the animation is referenced relatively, with a poster.
  EXPECT_NE(html_->find("src=\"data:image/jpeg;base64,"), std::string::npos);
  const auto video = html_->find("<video controls preload=\"none\" poster=\"data:image/");
  ASSERT_NE(video, std::string::npos);
  EXPECT_NE(html_->find("src=\"animation/original.mp4\"", video), std::string::npos);
}

TEST_F(StudyReport, TablesCarryTheMaximaAndReductionsOfTheResults) {
  // The Table-4 form: the stored reduction of the composite case, to one decimal.
  nlohmann::json s = nlohmann::json::parse(read_all(*dir_ / "summary.json"));
  const double red =
      s["cases"][2]["reduction_vs_baseline_percent"]["main-span-centre"]["deflection"];
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", red);
  auto scheme = html_->find("id=\"scheme-longitudinal-beams\"");
  ASSERT_NE(scheme, std::string::npos);
  EXPECT_NE(html_->find(buf, scheme), std::string::npos) << buf;
  // Ranking: the longitudinal beams (factor 0.61 best case) beat the deck (0.86).
  auto ranking = html_->find("id=\"ranking\"");
  auto first =
      html_->find("<strong>Scheme 1: addition of longitudinal beams</strong> ranks first", ranking);
  EXPECT_NE(first, std::string::npos);
}

TEST_F(StudyReport, ShowsAccelerationBandsAndPairedReductions) {
  const auto bands = html_->find("id=\"acceleration-bands\"");
  ASSERT_NE(bands, std::string::npos);
  const auto bands_end = html_->find("</section>", bands);
  EXPECT_LT(html_->find("above 2 Hz", bands), bands_end);
  EXPECT_LT(html_->find("(64%)", bands), bands_end);
  // Case 1 (the first variant) carries a paired acceleration reduction of 12.5 +- 2.3 %.
  const auto paper = html_->find("id=\"paper-comparison\"");
  ASSERT_NE(paper, std::string::npos);
  EXPECT_NE(html_->find("12.5 \u00b1 2.3%", paper), std::string::npos);
}

// Sections of one group that change together read as one row with the value range.
TEST_F(StudyReport, ModelChangesAreGroupedBySectionGroup) {
  const auto model = html_->find("id=\"model\"");
  ASSERT_NE(model, std::string::npos);
  const auto end = html_->find("</section>", model);
  const auto row = html_->find("deck EA_N (2 sections)", model);
  ASSERT_LT(row, end);
  EXPECT_EQ(html_->find("deck-edge EA_N", model), std::string::npos);
  // The edge section's EIy does not change, so only the main deck section's row remains.
  EXPECT_LT(html_->find("deck EIy_N_m2<", model), end);
}

TEST_F(StudyReport, IsRewrittenAtomicallyWithoutLeftovers) {
  write_report(*dir_);
  for (const auto& e : fs::directory_iterator(*dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(Report, MissingSummaryIsAnInputErrorNamingIt) {
  auto dir = testing::fixture_dir("empty");
  try {
    write_report(dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos) << e.what();
    EXPECT_EQ(e.exit_code(), ExitCode::kBadInput);
  }
  EXPECT_FALSE(fs::exists(dir / "report.html"));
}

TEST(Report, AWronglyTypedFieldNamesItsKeyPath) {
  auto dir = testing::fixture_dir("bad-type");
  testing::write_synthetic_results(dir);
  nlohmann::ordered_json s = nlohmann::ordered_json::parse(read_all(dir / "summary.json"));
  s["cases"][1]["probes"]["main-span-centre"]["deflection_min_m"] = "big";
  std::ofstream(dir / "summary.json") << s.dump();
  try {
    write_report(dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cases[1].probes.main-span-centre.deflection_min_m"),
              std::string::npos)
        << e.what();
  }
}

TEST(Report, ASingleCaseShowsItsHistoriesAndNoSchemes) {
  auto dir = testing::fixture_dir("single");
  testing::write_synthetic_results(dir, {.study = false, .history_rows = 2000});
  write_report(dir);
  const std::string html = read_all(dir / "report.html");
  auto check = testing::check_html(html);
  for (const auto& e : check.errors) ADD_FAILURE() << e;
  auto has = [&](const char* id) {
    return std::find(check.ids.begin(), check.ids.end(), id) != check.ids.end();
  };
  EXPECT_TRUE(has("histories"));
  EXPECT_TRUE(has("fig-history-midspan-deflection"));
  EXPECT_FALSE(has("ranking"));
  EXPECT_EQ(html.find("data-scheme="), std::string::npos);
}

TEST(Report, MissingOptionalFilesAreNotedNotFatal) {
  auto dir = testing::fixture_dir("missing-files");
  testing::write_synthetic_results(dir);
  fs::remove(dir / "histories" / "deck-30cm.csv");
  fs::remove(dir / "road" / "original-psd.csv");
  write_report(dir);
  const std::string html = read_all(dir / "report.html");
  EXPECT_NE(html.find("id=\"input-notes\""), std::string::npos);
  EXPECT_NE(html.find("histories/deck-30cm.csv is missing"), std::string::npos);
  EXPECT_NE(html.find("road/original-psd.csv is missing"), std::string::npos);
  EXPECT_NE(html.find("animation/side-by-side.mp4&#39; is missing"), std::string::npos);
  EXPECT_TRUE(testing::check_html(html).errors.empty());
}

// Issue 17: a still that is a symbolic link to a file outside the results folder (here
// a secret beside it) is not embedded; the report says so instead.
TEST(Report, SymlinksOutOfTheResultsFolderAreNotFollowed) {
  auto root = testing::fixture_dir("symlink");
  const fs::path dir = root / "results";
  testing::write_synthetic_results(dir);
  const std::string secret = "SECRET-OUTSIDE-THE-RESULTS-FOLDER";
  std::ofstream(root / "secret.png") << secret;
  fs::remove(dir / "stills" / "original-three-quarter.png");
  fs::create_symlink(root / "secret.png", dir / "stills" / "original-three-quarter.png");
  // A linked folder leads outside as well.
  fs::create_directories(root / "elsewhere");
  std::ofstream(root / "elsewhere" / "original.csv") << "station_m,left_m,right_m\n0,0,0\n";
  fs::rename(dir / "road", dir / "road-real");
  fs::create_directory_symlink(root / "elsewhere", dir / "road");
  write_report(dir);
  const std::string html = read_all(dir / "report.html");
  EXPECT_EQ(html.find(base64_encode(secret).substr(0, 24)), std::string::npos);
  EXPECT_NE(
      html.find("&#39;stills/original-three-quarter.png&#39; leads outside the results folder"),
      std::string::npos);
  EXPECT_NE(html.find("&#39;road/original.csv&#39; leads outside the results folder"),
            std::string::npos);
  EXPECT_EQ(html.find("id=\"fig-road-profile\""), std::string::npos);
  // A link that stays inside the folder is followed.
  fs::remove(dir / "road");
  fs::create_directory_symlink("road-real", dir / "road");
  write_report(dir);
  EXPECT_NE(read_all(dir / "report.html").find("id=\"fig-road-profile\""), std::string::npos);
}

/// Every href/src/poster value of the HTML that is not a data: URI or an in-page anchor.
std::vector<std::string> links(const std::string& html) {
  std::vector<std::string> out;
  for (const char* attr : {" href=\"", " src=\"", " poster=\""}) {
    for (auto p = html.find(attr); p != std::string::npos; p = html.find(attr, p + 1)) {
      const auto start = p + std::strlen(attr);
      const std::string v = html.substr(start, html.find('"', start) - start);
      if (v.rfind("data:", 0) == 0 || v.rfind("#", 0) == 0) continue;
      out.push_back(v);
    }
  }
  return out;
}

/// %XX sequences decoded (the report percent-encodes file names).
std::string url_decode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

TEST_F(StudyReport, EveryLinkedFileExists) {
  const auto l = links(*html_);
  EXPECT_GE(l.size(), 10u);  // full stills, the animation
  for (const auto& v : l) EXPECT_TRUE(fs::exists(*dir_ / url_decode(v))) << v;
  // The missing side-by-side video is noted, not linked.
  EXPECT_EQ(html_->find("src=\"animation/side-by-side.mp4\""), std::string::npos);
}

TEST_F(StudyReport, SummaryComesFirstWithTheFindingAndTheHeadlineTable) {
  const auto summary = html_->find("<section id=\"summary\">");
  ASSERT_NE(summary, std::string::npos);
  EXPECT_LT(summary, html_->find("<nav"));
  EXPECT_LT(summary, html_->find("<main"));
  const std::string s = html_->substr(summary, html_->find("</section>", summary) - summary);
  EXPECT_NE(s.find("<strong>Scheme 1: addition of longitudinal beams works best</strong>"),
            std::string::npos);
  // The paper's peaks rank the schemes the same way in the fixture.
  EXPECT_NE(s.find("The paper ranks the schemes in the same order"), std::string::npos);
  // The magnitude gap cites the computed reason (here the truck-weight explanation).
  EXPECT_NE(s.find("SYNTHETIC-WEIGHT-EXPLANATION"), std::string::npos);
  // Added mass and the stiffness of what the schemes change, per scheme.
  EXPECT_NE(s.find("t (+"), std::string::npos);
  EXPECT_NE(s.find("EI<sub>y</sub> \u00d7"), std::string::npos);
  // One still and the side-by-side slot.
  EXPECT_NE(s.find("class=\"summary-media\""), std::string::npos);
  EXPECT_NE(s.find("data:image/jpeg;base64,"), std::string::npos);
}

TEST_F(StudyReport, ComfortSectionGivesVerdictsWithNumbers) {
  const auto c = html_->find("<section id=\"comfort\">");
  ASSERT_NE(c, std::string::npos);
  const std::string s = html_->substr(c, html_->find("</section>", c) - c);
  for (const char* text : {"ISO 2631-1", "W<sub>k</sub>", "EN 1990", "A2.4.3.2", "Setra", "VDV",
                           "Verdicts", "<strong>exceeded</strong>", "within"})
    EXPECT_NE(s.find(text), std::string::npos) << text;
  // Baseline: a_w = 0.52 m/s^2 (fixture), read as "a little ... to fairly uncomfortable".
  EXPECT_NE(s.find("0.5200"), std::string::npos);
  EXPECT_NE(s.find("a little uncomfortable to fairly uncomfortable"), std::string::npos);
}

TEST_F(StudyReport, TyreForcesArePlottedFromTheSolversColumns) {
  const auto f = html_->find("id=\"fig-vehicle-truck-tyres\"");
  ASSERT_NE(f, std::string::npos);
  const std::string body = html_->substr(f, html_->find("</figure>", f) - f);
  std::size_t panels = 0;
  for (auto q = body.find("<svg"); q != std::string::npos; q = body.find("<svg", q + 1)) ++panels;
  EXPECT_EQ(panels, 3u);  // one per axle
  for (const char* tyre : {"axle1-left", "axle1-right", "axle3-right"})
    EXPECT_NE(body.find(tyre), std::string::npos) << tyre;
}

TEST_F(StudyReport, PaperComparisonIsAChartWithStandardErrorsAndACitation) {
  const auto p = html_->find("<section id=\"paper-comparison\">");
  ASSERT_NE(p, std::string::npos);
  const std::string s = html_->substr(p, html_->find("</section>", p) - p);
  EXPECT_NE(s.find("<cite>Reinforcement Effect Evaluation on Dynamic Characteristics of an Arch "
                   "Bridge Based on Vehicle-Bridge Coupled Vibration Analysis</cite>"),
            std::string::npos);
  EXPECT_NE(s.find("data-figure=\"paper-reductions\" data-quantity=\"acceleration\""),
            std::string::npos);
  // The paired reduction of case 1 (12.5 +- 2.3 %) is drawn with its error bar.
  EXPECT_NE(s.find("12.5 \u00b1 2.3"), std::string::npos);
  // Truck weight table (physics work), with its explanation.
  EXPECT_NE(s.find("Peak response against truck weight"), std::string::npos);
  EXPECT_NE(s.find("353.2"), std::string::npos);
}

TEST_F(StudyReport, MonteCarloBarsMarkThePrimaryRealisationAndThePaper) {
  const auto f = html_->find("id=\"fig-mc-deflection\"");
  ASSERT_NE(f, std::string::npos);
  const std::string body = html_->substr(f, html_->find("</figure>", f) - f);
  EXPECT_NE(body.find("r=\"4.5\" fill=\"#ffffff\""), std::string::npos);  // primary ring
  EXPECT_NE(body.find("paper (its Tables"), std::string::npos);
  EXPECT_NE(body.find("stroke-width=\"2.5\""), std::string::npos);  // paper ticks
}

TEST_F(StudyReport, ChartsAndTablesAreLabelledForScreenReaders) {
  std::size_t svgs = 0, titles = 0, tables = 0, captions = 0;
  for (auto q = html_->find("<svg"); q != std::string::npos; q = html_->find("<svg", q + 1)) {
    ++svgs;
    const auto close = html_->find('>', q);
    if (html_->compare(close + 1, 8, "\n<title>") == 0) ++titles;
  }
  for (auto q = html_->find("<table"); q != std::string::npos; q = html_->find("<table", q + 1)) {
    ++tables;
    if (html_->find("<caption>", q) < html_->find("<thead>", q)) ++captions;
  }
  EXPECT_GT(svgs, 10u);
  EXPECT_EQ(titles, svgs);
  EXPECT_EQ(captions, tables);
  EXPECT_NE(html_->find("<th scope=\"col\">"), std::string::npos);
  EXPECT_NE(html_->find("<th scope=\"row\">"), std::string::npos);
  // Distinct alt text per still.
  std::set<std::string> alts;
  std::size_t n = 0;
  for (auto q = html_->find(" alt=\""); q != std::string::npos; q = html_->find(" alt=\"", q + 1)) {
    ++n;
    alts.insert(html_->substr(q, html_->find('"', q + 6) - q));
  }
  EXPECT_GE(n, 10u);
  EXPECT_EQ(alts.size() + 1, n);  // the summary still and its copy in the gallery share one alt
}

TEST_F(StudyReport, CountsPrintAsIntegersAndVariantAssumptionsNameTheirCase) {
  EXPECT_EQ(html_->find("83.00"), std::string::npos);
  EXPECT_NE(html_->find("<td class=\"num\">83</td>"), std::string::npos);
  EXPECT_NE(html_->find("<li><strong>Composite &lt;script&gt;"), std::string::npos);
  EXPECT_NE(html_->find("(fixity factor 1.00)</li>"), std::string::npos);
  // Waviness from summary.json, not assumed.
  EXPECT_NE(html_->find("waviness w = 2"), std::string::npos);
}

TEST_F(StudyReport, ModeShapesArePairedByMac) {
  const auto m = html_->find("<section id=\"mode-shapes\">");
  ASSERT_NE(m, std::string::npos);
  const std::string s = html_->substr(m, html_->find("</section>", m) - m);
  // One panel per baseline mode (six in the fixture), and the table pairs the baseline's
  // mode 2 with deck-35cm's mode 3 (their shapes swap places) with MAC 1.
  std::size_t panels = 0;
  for (auto q = s.find("<svg"); q != std::string::npos; q = s.find("<svg", q + 1)) ++panels;
  EXPECT_EQ(panels, 6u);
  const auto row2 = s.find("<th scope=\"row\">2 (");
  ASSERT_NE(row2, std::string::npos);
  const std::string row = s.substr(row2, s.find("</tr>", row2) - row2);
  EXPECT_NE(row.find("<td>3: "), std::string::npos) << row;
  EXPECT_NE(row.find("MAC 1.00"), std::string::npos);
}

TEST_F(StudyReport, EnvelopesAlongTheDeckPerSchemeWithSpanBoundaries) {
  const auto m = html_->find("<section id=\"envelopes\">");
  ASSERT_NE(m, std::string::npos);
  const std::string s = html_->substr(m, html_->find("</section>", m) - m);
  // Two figures (deflection, acceleration), one panel per scheme (two) in each.
  for (const char* id : {"fig-envelope-deflection", "fig-envelope-acceleration"}) {
    const auto f = s.find(std::string("id=\"") + id + "\"");
    ASSERT_NE(f, std::string::npos) << id;
    const std::string fig = s.substr(f, s.find("</figure>", f) - f);
    std::size_t panels = 0;
    for (auto q = fig.find("<svg"); q != std::string::npos; q = fig.find("<svg", q + 1)) ++panels;
    EXPECT_EQ(panels, 2u) << id;
    // The two interior span boundaries at 127 m and 275 m, labelled with their spans.
    EXPECT_NE(fig.find(">1|2<"), std::string::npos) << id;
    EXPECT_NE(fig.find(">2|3<"), std::string::npos) << id;
  }
  // The fixture's worst deflection is -6 mm x factor at x = 201 m: composite (0.61) gives
  // -3.660 mm there, 39.0 % below the baseline's -6.000 mm.
  const auto row = s.find("&amp; beams</th>");
  ASSERT_NE(row, std::string::npos);
  const std::string tr = s.substr(row, s.find("</tr>", row) - row);
  EXPECT_NE(tr.find(">-3.660<"), std::string::npos) << tr;
  EXPECT_NE(tr.find("201.0 (span 2)"), std::string::npos) << tr;
  EXPECT_NE(tr.find("deflection -39.0%"), std::string::npos) << tr;
  EXPECT_NE(s.find(">-6.000<"), std::string::npos);
}

// A gallery copies only the files its report links, so a poster PNG named in summary.json
// may be absent: the video then takes the stills as its poster rather than showing black.
TEST(Report, EveryVideoHasAPosterEvenWhenTheNamedPosterIsMissing) {
  auto dir = testing::fixture_dir("posters");
  testing::write_synthetic_results(dir);
  std::ofstream(dir / "animation" / "side-by-side.mp4") << "placeholder";
  auto summary = nlohmann::json::parse(read_all(dir / "summary.json"));
  summary["side_by_side_poster"] = "animation/side-by-side-poster.png";
  for (auto& c : summary["cases"])
    c["poster"] = "animation/" + c["name"].get<std::string>() + "-poster.png";
  std::ofstream(dir / "summary.json") << summary.dump();
  write_report(dir);
  const std::string html = read_all(dir / "report.html");
  std::size_t videos = 0;
  for (auto p = html.find("<video"); p != std::string::npos; p = html.find("<video", p + 1)) {
    ++videos;
    const std::string tag = html.substr(p, html.find('>', p) - p);
    EXPECT_NE(tag.find(" poster=\"data:image/"), std::string::npos) << tag.substr(0, 80);
  }
  EXPECT_GE(videos, 3u);  // the summary's and the media section's side by side, a case's
}

// The report of a study at the renderer's real still size stays under 2 MB.
TEST(Report, AStudyWithFullSizeStillsStaysUnderTwoMegabytes) {
  auto dir = testing::fixture_dir("size");
  testing::write_synthetic_results(dir, {.still_width = 1280});
  write_report(dir);
  const auto size = fs::file_size(dir / "report.html");
  EXPECT_LT(size, 2'000'000u) << size << " bytes";
}

// The gallery in the source tree: every file its report links is beside it, and the
// report is under 2 MB (scripts/refresh-gallery.sh copies what the report links).
TEST(Gallery, ReportLinksOnlyFilesThatAreThereAndIsSmall) {
  const fs::path gallery = fs::path(VBI_SOURCE_DIR) / "gallery";
  if (!fs::exists(gallery / "report.html")) GTEST_SKIP() << "no gallery/report.html";
  const std::string html = read_all(gallery / "report.html");
  for (const auto& v : links(html)) EXPECT_TRUE(fs::exists(gallery / url_decode(v))) << v;
  EXPECT_LT(html.size(), 2'000'000u);
}

}  // namespace
}  // namespace vbi::report
