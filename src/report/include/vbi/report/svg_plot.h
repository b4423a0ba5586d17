#pragma once
// Inline SVG charts for the report: line plots (time histories, road profile,
// log-log PSD) and horizontal bar charts with error bars (Monte Carlo statistics).
// The output is an <svg> element for embedding in HTML5 (no XML namespace, no scripts).
#include <string>
#include <vector>

namespace vbi::report {

/// Okabe & Ito's colour-blind-safe palette (Okabe, Ito 2008, "Color Universal Design").
const std::vector<std::string>& palette();

struct LineSeries {
  std::string label;      ///< legend text (escaped when written)
  std::vector<double> x;  ///< abscissae in axis units, non-decreasing for decimation
  std::vector<double> y;  ///< ordinates in axis units
  int colour = 0;         ///< index into palette()
  int dash = 0;           ///< 0 solid, 1 dashed, 2 dotted, 3 dash-dot
  double width = 1.4;     ///< stroke width in px
  std::string stroke;     ///< CSS colour overriding the palette (e.g. grey for a backdrop)
  /// Peak marker: 0 none, -1 at the most negative value, +1 at the largest |y|; the
  /// marker carries the value as a label.
  int peak = 0;
  bool in_legend = true;  ///< false: drawn but not listed
};

/// A vertical line across the plot area (span boundaries, a zoom window's edges).
struct VerticalMarker {
  double x = 0;       ///< axis units
  std::string label;  ///< written at the top of the line
};

/// A horizontal reference line (e.g. a paper's peak value).
struct ReferenceLine {
  double y = 0;       ///< axis units
  std::string label;  ///< written at the right end
  int colour = 0;     ///< palette index
};

struct LinePlot {
  std::string x_label;  ///< with unit, e.g. "time t (s)"
  std::string y_label;  ///< with unit
  bool log_x = false;
  bool log_y = false;
  bool include_zero_y = false;  ///< keep y = 0 in range (deflections)
  int width = 880;              ///< px (viewBox; scales to the page width)
  int height = 320;             ///< px
  std::string title;            ///< accessible name (<title>), also the tooltip
  double x_min = 0, x_max = 0;  ///< shown x range when x_max > x_min (a zoom), else the data
  std::vector<LineSeries> series;
  std::vector<VerticalMarker> vmarkers;
  std::vector<ReferenceLine> references;
};

/// An <svg> line plot; series are min/max decimated to the plot width.
std::string render_line_plot(const LinePlot& plot);

struct BarRow {
  std::string label;            ///< category, left of the bar
  double value = 0;             ///< bar end (axis units)
  double spread = 0;            ///< half-length of the error bar (>= 0), 0 for none
  std::vector<double> samples;  ///< individual values drawn as dots (may be empty)
  int colour = 0;               ///< index into palette()
  double opacity = 0.55;        ///< fill opacity of the bar
  int highlight = -1;           ///< index of a sample drawn as a larger ring (primary run)
  double reference = 0;         ///< a reference value drawn as a tick on the row
  bool has_reference = false;
  std::string group;  ///< heading drawn above the first row of each group
};

struct BarChart {
  std::string value_label;      ///< axis label with unit
  int width = 880;              ///< px
  std::string title;            ///< accessible name (<title>)
  std::string reference_label;  ///< legend text of the reference ticks ("" for none)
  std::vector<BarRow> rows;
};

/// A horizontal bar chart: one bar per row from zero to value, +- spread whiskers.
std::string render_bar_chart(const BarChart& chart);

}  // namespace vbi::report
