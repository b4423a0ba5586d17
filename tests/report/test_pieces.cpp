// The report's building blocks: min/max decimation, nice ticks, base64, CSV reading, the
// line plot's peak labels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "synthetic_results.h"
#include "vbi/core/error.h"
#include "vbi/report/base64.h"
#include "vbi/report/csv.h"
#include "vbi/report/decimate.h"
#include "vbi/report/svg_plot.h"
#include "vbi/report/ticks.h"

namespace vbi::report {
namespace {

TEST(Decimate, KeepsGlobalMinimumAndMaximumOfALongNoisyHistory) {
  std::vector<double> t, y;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    t.push_back(i * 1e-4);
    y.push_back(std::sin(0.003 * i) + 0.2 * std::sin(1.7 * i));
  }
  // Single-sample spikes, the kind a maximum-acceleration table reports.
  y[31337] = 5.0;
  y[77777] = -4.0;
  Polyline d = decimate_minmax(t, y, 800);
  EXPECT_LE(d.x.size(), 2u * 800u + 2u);
  EXPECT_EQ(*std::max_element(d.y.begin(), d.y.end()), 5.0);
  EXPECT_EQ(*std::min_element(d.y.begin(), d.y.end()), -4.0);
  EXPECT_EQ(d.x.front(), t.front());
  EXPECT_EQ(d.x.back(), t.back());
  EXPECT_TRUE(std::is_sorted(d.x.begin(), d.x.end()));
}

TEST(Decimate, EveryPixelColumnKeepsItsOwnExtremes) {
  std::vector<double> t, y;
  for (int i = 0; i < 10000; ++i) {
    t.push_back(i);
    y.push_back(std::sin(i * 0.37) * (1 + i % 7));
  }
  const int columns = 50;
  Polyline d = decimate_minmax(t, y, columns);
  const double span = t.back() - t.front();
  for (int c = 0; c < columns; ++c) {
    double lo = 1e300, hi = -1e300, dlo = 1e300, dhi = -1e300;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (std::min(columns - 1, static_cast<int>(t[i] / span * columns)) == c)
        lo = std::min(lo, y[i]), hi = std::max(hi, y[i]);
    for (std::size_t i = 0; i < d.x.size(); ++i)
      if (std::min(columns - 1, static_cast<int>(d.x[i] / span * columns)) == c)
        dlo = std::min(dlo, d.y[i]), dhi = std::max(dhi, d.y[i]);
    EXPECT_EQ(lo, dlo) << "column " << c;
    EXPECT_EQ(hi, dhi) << "column " << c;
  }
}

TEST(Decimate, ShortSeriesAreUnchangedAndNonFiniteSamplesDropped) {
  std::vector<double> t{0, 1, 2, 3}, y{1, NAN, 3, 4};
  Polyline d = decimate_minmax(t, y, 100);
  EXPECT_EQ(d.x, (std::vector<double>{0, 2, 3}));
  EXPECT_EQ(d.y, (std::vector<double>{1, 3, 4}));
}

TEST(Ticks, StepsAreNiceAndCoverTheRange) {
  for (auto [lo, hi] : std::vector<std::pair<double, double>>{
           {0, 15}, {-6.176, 0.9}, {0.0013, 0.0205}, {-1.769, 1.769}, {3, 3}, {1e5, 3.2e5}}) {
    LinearAxis a = nice_axis(lo, hi, 6);
    EXPECT_LE(a.lo, lo);
    EXPECT_GE(a.hi, hi);
    ASSERT_GE(a.ticks.size(), 2u);
    EXPECT_LE(a.ticks.size(), 13u);
    const double mag = std::pow(10.0, std::floor(std::log10(a.step)));
    const double m = a.step / mag;
    EXPECT_TRUE(std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 2.5) < 1e-9 ||
                std::abs(m - 5) < 1e-9)
        << "step " << a.step;
    for (double t : a.ticks) EXPECT_NEAR(std::remainder(t, a.step), 0.0, 1e-9 * a.step);
  }
}

TEST(Ticks, LabelsShowAsManyDecimalsAsTheStepNeeds) {
  EXPECT_EQ(format_tick(0.005, 0.005), "0.005");
  EXPECT_EQ(format_tick(-2.5, 2.5), "-2.5");
  EXPECT_EQ(format_tick(0.75, 0.25), "0.75");
  EXPECT_EQ(format_tick(10, 5), "10");
  EXPECT_EQ(format_tick(0, 0.1), "0");
  EXPECT_EQ(decade_ticks(0.011, 2.83), (std::vector<int>{-2, -1, 0, 1}));
}

TEST(Base64, MatchesTheTestVectorsOfRfc4648) {
  // RFC 4648, section 10.
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64_encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
}

TEST(Csv, ReadsColumnsByNameAndToleratesExtraOnes) {
  auto dir = testing::fixture_dir("csv");
  std::ofstream(dir / "h.csv") << "t_s,p.w_m,extra\n0,1.5,x\n0.1,-2e-3,y\r\n\n";
  CsvTable t = read_csv(dir / "h.csv");
  ASSERT_EQ(t.rows(), 2u);
  ASSERT_NE(t.column("p.w_m"), nullptr);
  EXPECT_EQ((*t.column("p.w_m"))[1], -2e-3);
  EXPECT_TRUE(std::isnan((*t.column("extra"))[0]));
  EXPECT_EQ(t.column("missing"), nullptr);
}

TEST(Csv, ARowWithTheWrongCellCountNamesFileAndLine) {
  auto dir = testing::fixture_dir("csv-bad");
  std::ofstream(dir / "h.csv") << "a,b\n1,2\n3\n";
  try {
    read_csv(dir / "h.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("h.csv:3"), std::string::npos) << e.what();
  }
}

// The values written beside the peak rings, in the order drawn: the ring's centre and the
// label's anchor, in px.
struct PeakLabel {
  double ring_x, ring_y, x, y;
};
// The number after the first `attr="` at or after `from` in `svg`, and where it ends.
double attribute(const std::string& svg, const std::string& attr, std::size_t& from) {
  const std::string key = attr + "=\"";
  from = svg.find(key, from);
  if (from == std::string::npos) throw std::runtime_error("no " + attr);
  from += key.size();
  return std::stod(svg.substr(from, svg.find('"', from) - from));
}
std::vector<PeakLabel> peak_labels(const std::string& svg) {
  // A peak is a ring followed by its label: <circle cx cy .../><text x y ...>.
  std::vector<PeakLabel> out;
  for (std::size_t at = svg.find("<circle "); at != std::string::npos;
       at = svg.find("<circle ", at)) {
    PeakLabel p{};
    p.ring_x = attribute(svg, "cx", at);
    p.ring_y = attribute(svg, "cy", at);
    p.x = attribute(svg, "x", at = svg.find("<text ", at));
    p.y = attribute(svg, "y", at);
    out.push_back(p);
  }
  return out;
}

// Two schemes' envelopes peaking at the same station (the deck's end in the built-in study's
// acceleration envelope): their values must not be drawn over each other, and a peak with
// no neighbour keeps its place beside the ring.
TEST(LinePlot, PeakValuesAtTheSamePlaceDoNotOverlap) {
  LinePlot plot;
  plot.x_label = "x (m)";
  plot.y_label = "a (m/s2)";
  // Cases 0, 1 and 3 peak at the right end (2.85, 2.88, 2.88: the built-in study's
  // suspender scheme and its baseline), case 2 in the middle.
  const double end_peak[] = {2.85, 2.88, 0.0, 2.88};
  for (int c = 0; c < 4; ++c) {
    LineSeries s;
    s.label = "case " + std::to_string(c);
    s.colour = c;
    s.peak = 1;
    for (int i = 0; i <= 400; ++i) {
      s.x.push_back(i);
      s.y.push_back(i == 400 ? end_peak[c] : (c == 2 && i == 200 ? 2.5 : 1.0));
    }
    plot.series.push_back(std::move(s));
  }
  const auto labels = peak_labels(render_line_plot(plot));
  ASSERT_EQ(labels.size(), 4u);
  // No two labels at the end within a line of each other.
  for (std::size_t a : {0u, 1u, 3u})
    for (std::size_t b : {0u, 1u, 3u}) {
      if (a >= b) continue;
      EXPECT_GE(std::abs(labels[a].y - labels[b].y), 14.0 - 0.11) << a << ", " << b;
    }
  // px, as the SVG writes them (one decimal).
  constexpr double kPx = 0.11;
  // The first at the end is right-aligned left of its ring, where a lone label goes: 6 px
  // above a maximum, or 14 px below it at the top of the plot.
  EXPECT_NEAR(labels[0].x, labels[0].ring_x - 6, kPx);
  const double dy = labels[0].y - labels[0].ring_y;
  EXPECT_TRUE(std::abs(dy + 6) < kPx || std::abs(dy - 14) < kPx) << dy;
  // The second shares its x and is moved at least a line (14 px) off the first.
  EXPECT_NEAR(labels[1].x, labels[0].x, kPx);
  EXPECT_GE(std::abs(labels[1].y - labels[0].y), 14.0 - kPx);
  // The middle one has no neighbour: right of its ring, 6 px above it.
  EXPECT_NEAR(labels[2].x, labels[2].ring_x + 6, kPx);
  EXPECT_NEAR(labels[2].y, labels[2].ring_y - 6, kPx);
}

}  // namespace
}  // namespace vbi::report
