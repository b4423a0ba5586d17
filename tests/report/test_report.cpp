// Whole reports of synthetic results folders: structure, plots, escaping, no network.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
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
  for (const char* id :
       {"overview", "ranking", "model", "vehicle", "road", "modal", "maxima",
        "scheme-longitudinal-beams", "scheme-deck", "acceleration-bands", "monte-carlo",
        "paper-comparison", "vehicle-responses", "media", "fig-road-profile", "fig-road-psd"})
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

TEST_F(StudyReport, EveryHistoryPlotOverlaysBaselineAndBothCases) {
  // Each scheme plot is <figure ... data-scheme=...><svg>...</svg>: count its polylines.
  int figures = 0;
  for (auto p = html_->find("<figure"); p != std::string::npos; p = html_->find("<figure", p + 1)) {
    const auto tag_end = html_->find('>', p);
    if (html_->substr(p, tag_end - p).find("data-scheme=") == std::string::npos) continue;
    const std::string body = html_->substr(tag_end, html_->find("</figure>", p) - tag_end);
    std::size_t lines = 0;
    for (auto q = body.find("<polyline"); q != std::string::npos; q = body.find("<polyline", q + 1))
      ++lines;
    EXPECT_EQ(lines, 3u);
    EXPECT_NE(body.find("time t (s)"), std::string::npos);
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
  // The still is embedded, the animation is referenced relatively.
  EXPECT_NE(html_->find("src=\"data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html_->find("<video controls preload=\"metadata\" src=\"animation/original.mp4\""),
            std::string::npos);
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
  fs::remove(dir / "stills" / "original.png");
  fs::create_symlink(root / "secret.png", dir / "stills" / "original.png");
  // A linked folder leads outside as well.
  fs::create_directories(root / "elsewhere");
  std::ofstream(root / "elsewhere" / "original.csv") << "station_m,left_m,right_m\n0,0,0\n";
  fs::rename(dir / "road", dir / "road-real");
  fs::create_directory_symlink(root / "elsewhere", dir / "road");
  write_report(dir);
  const std::string html = read_all(dir / "report.html");
  EXPECT_EQ(html.find(base64_encode(secret).substr(0, 24)), std::string::npos);
  EXPECT_NE(html.find("&#39;stills/original.png&#39; leads outside the results folder"),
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

}  // namespace
}  // namespace vbi::report
