#include "vbi/report/svg_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "vbi/core/text.h"
#include "vbi/report/decimate.h"
#include "vbi/report/ticks.h"

namespace vbi::report {

const std::vector<std::string>& palette() {
  // Okabe & Ito (2008): black, blue, vermillion, bluish green, reddish purple,
  // orange, sky blue; yellow last because it is faint on white paper.
  static const std::vector<std::string> colours = {"#000000", "#0072B2", "#D55E00", "#009E73",
                                                   "#CC79A7", "#E69F00", "#56B4E9", "#F0E442"};
  return colours;
}

namespace {

constexpr double kFont = 12.0;
constexpr double kCharWidth = 6.8;  // average advance of a 12 px sans-serif glyph

const char* dash_pattern(int dash) {
  switch (dash % 4) {
    case 1:
      return "7 3";
    case 2:
      return "2 2";
    case 3:
      return "8 3 2 3";
    default:
      return "";
  }
}

std::string colour(int i) {
  const auto& p = palette();
  return p[static_cast<std::size_t>(std::abs(i)) % p.size()];
}

double text_width(const std::string& s) {
  // Count code points, not bytes, so labels with units like "m/s²" are not overestimated.
  std::size_t n = 0;
  for (unsigned char c : s)
    if ((c & 0xC0) != 0x80) ++n;
  return static_cast<double>(n) * kCharWidth;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

/// One axis of a line plot: maps data (already log10 for log axes) to pixels.
struct Axis {
  bool log = false;
  double lo = 0, hi = 1;
  std::vector<double> major;  // positions in transformed units
  std::vector<std::string> labels;
  std::vector<double> minor;  // log axes: 2..9 x 10^k

  void build(Range r, bool is_log, bool include_zero) {
    log = is_log;
    if (!r.valid()) r = Range{is_log ? -1.0 : 0.0, is_log ? 0.0 : 1.0};
    if (include_zero && !is_log) {
      r.lo = std::min(r.lo, 0.0);
      r.hi = std::max(r.hi, 0.0);
    }
    if (!is_log) {
      LinearAxis a = nice_axis(r.lo, r.hi, 6);
      lo = a.lo;
      hi = a.hi;
      major = a.ticks;
      for (double t : a.ticks) labels.push_back(format_tick(t, a.step));
      return;
    }
    // The data range (plus 2 %), with decade ticks inside it; whole decades only when
    // fewer than two decades would be labelled.
    const double pad = 0.02 * std::max(r.hi - r.lo, 0.5);
    lo = r.lo - pad;
    hi = r.hi + pad;
    if (std::floor(hi) - std::ceil(lo) < 1) {
      lo = std::floor(r.lo + 1e-9);
      hi = std::max(std::ceil(r.hi - 1e-9), lo + 1);
    }
    for (int k : decade_ticks(std::pow(10.0, lo), std::pow(10.0, hi))) {
      if (k < lo - 1e-9 || k > hi + 1e-9) continue;
      major.push_back(k);
      labels.push_back(fmt::format("1e{}", k));
    }
    for (int k = static_cast<int>(std::floor(lo)); k < static_cast<int>(std::ceil(hi)); ++k)
      for (int m = 2; m <= 9; ++m)
        if (k + std::log10(m) > lo && k + std::log10(m) < hi) minor.push_back(k + std::log10(m));
  }
};

/// Writes "10" with a superscript exponent for log labels "1eK", plain text otherwise.
std::string tick_text(const std::string& label) {
  if (label.rfind("1e", 0) == 0)
    return fmt::format("10<tspan dy=\"-5\" font-size=\"9\">{}</tspan>", label.substr(2));
  return html_escape(label);
}

std::string num(double v) { return fmt::format("{:.1f}", v); }

}  // namespace

std::string render_line_plot(const LinePlot& plot) {
  // Transform to axis units (log10 for log axes), dropping points a log axis cannot show.
  std::vector<Polyline> data;
  Range xr, yr;
  const bool zoom = plot.x_max > plot.x_min;
  for (const auto& s : plot.series) {
    Polyline p;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      double x = s.x[i], y = s.y[i];
      if (zoom && (x < plot.x_min || x > plot.x_max)) continue;
      if (plot.log_x) x = x > 0 ? std::log10(x) : std::numeric_limits<double>::quiet_NaN();
      if (plot.log_y) y = y > 0 ? std::log10(y) : std::numeric_limits<double>::quiet_NaN();
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      p.x.push_back(x);
      p.y.push_back(y);
      xr.add(x);
      yr.add(y);
    }
    data.push_back(std::move(p));
  }
  for (const auto& r : plot.references) yr.add(plot.log_y ? std::log10(r.y) : r.y);
  if (zoom && !plot.log_x) {
    xr.add(plot.x_min);
    xr.add(plot.x_max);
  }
  Axis ax, ay;
  ax.build(xr, plot.log_x, false);
  ay.build(yr, plot.log_y, plot.include_zero_y);
  if (!plot.log_x && xr.valid()) {
    // Time and station axes start and end with the data, not at the next nice tick.
    ax.lo = xr.lo;
    ax.hi = xr.hi > xr.lo ? xr.hi : xr.lo + 1;
    std::vector<double> major;
    std::vector<std::string> labels;
    for (std::size_t i = 0; i < ax.major.size(); ++i)
      if (ax.major[i] >= ax.lo - 1e-9 * (ax.hi - ax.lo) &&
          ax.major[i] <= ax.hi + 1e-9 * (ax.hi - ax.lo)) {
        major.push_back(ax.major[i]);
        labels.push_back(ax.labels[i]);
      }
    ax.major = major;
    ax.labels = labels;
  }

  // Layout: legend rows above the plot area, tick labels left and below.
  const double width = plot.width;
  double label_w = 0;
  for (const auto& l : ay.labels) label_w = std::max(label_w, text_width(l));
  // A common minimum keeps the plot areas of stacked figures aligned.
  const double left = std::max(84.0, 30 + label_w + 8);
  const double right = 18;
  std::vector<std::pair<double, double>> legend_pos;  // (x, row)
  int legend_rows = 0;
  {
    double x = left;
    int row = 0;
    for (const auto& s : plot.series) {
      if (!s.in_legend) {
        legend_pos.emplace_back(-1, -1);
        continue;
      }
      const double w = 30 + text_width(s.label) + 18;
      if (x + w > width - right && x > left) {
        x = left;
        ++row;
      }
      legend_pos.emplace_back(x, row);
      x += w;
    }
    legend_rows = plot.series.empty() ? 0 : row + 1;
  }
  const double top = 10 + legend_rows * 18 + 8;
  const double bottom = 46;
  const double height = plot.height + legend_rows * 18;
  const double pw = width - left - right;
  const double ph = height - top - bottom;
  auto px = [&](double x) { return left + (x - ax.lo) / (ax.hi - ax.lo) * pw; };
  auto py = [&](double y) { return top + ph - (y - ay.lo) / (ay.hi - ay.lo) * ph; };

  std::string svg = fmt::format(
      "<svg class=\"chart\" viewBox=\"0 0 {} {}\" width=\"{}\" height=\"{}\" role=\"img\" "
      "font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"{}\">\n",
      width, num(height), width, num(height), kFont);
  if (!plot.title.empty()) svg += "<title>" + html_escape(plot.title) + "</title>\n";
  svg += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#ffffff\" stroke=\"none\"/>\n",
      num(left), num(top), num(pw), num(ph));
  // Grid: minor lines first so major lines and data draw over them.
  svg += "<g stroke=\"#ececec\" stroke-width=\"0.8\">";
  for (double m : ax.minor)
    svg += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\"/>", num(px(m)), num(top),
                       num(top + ph));
  for (double m : ay.minor)
    svg += fmt::format("<line x1=\"{1}\" y1=\"{0}\" x2=\"{2}\" y2=\"{0}\"/>", num(py(m)), num(left),
                       num(left + pw));
  svg += "</g>\n<g stroke=\"#c8c8c8\" stroke-width=\"0.8\">";
  for (double t : ax.major)
    svg += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\"/>", num(px(t)), num(top),
                       num(top + ph));
  for (double t : ay.major)
    svg += fmt::format("<line x1=\"{1}\" y1=\"{0}\" x2=\"{2}\" y2=\"{0}\"/>", num(py(t)), num(left),
                       num(left + pw));
  svg += "</g>\n";
  if (!plot.log_y && ay.lo < 0 && ay.hi > 0)
    svg += fmt::format(
        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#888888\" stroke-width=\"1\"/>\n",
        num(left), num(py(0)), num(left + pw), num(py(0)));

  // Series, decimated to two points per pixel column.
  const int columns = std::max(1, static_cast<int>(pw));
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const auto& s = plot.series[i];
    Polyline d = decimate_minmax(data[i].x, data[i].y, columns);
    if (d.x.empty()) continue;
    std::string points;
    points.reserve(d.x.size() * 14);
    for (std::size_t k = 0; k < d.x.size(); ++k) {
      if (k) points += ' ';
      points += num(px(d.x[k]));
      points += ',';
      points += num(py(d.y[k]));
    }
    const char* dash = dash_pattern(s.dash);
    svg += fmt::format(
        "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"{} "
        "points=\"{}\"/>\n",
        s.stroke.empty() ? colour(s.colour) : s.stroke, s.width,
        *dash ? fmt::format(" stroke-dasharray=\"{}\"", dash) : std::string(), points);
  }

  // Span boundaries and other vertical markers, under the labels.
  for (const auto& m : plot.vmarkers) {
    const double mx = plot.log_x ? (m.x > 0 ? std::log10(m.x) : ax.lo - 1) : m.x;
    if (mx < ax.lo || mx > ax.hi) continue;
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#777777\" "
        "stroke-width=\"1\" stroke-dasharray=\"3 3\"/>",
        num(px(mx)), num(top), num(top + ph));
    // Labels run right of their line, or left of it, one line lower (clear of the previous
    // marker's label), when they would leave the plot area (about 6 px per character).
    const bool left_of = px(mx) + 3 + 6.0 * static_cast<double>(m.label.size()) > left + pw;
    if (!m.label.empty())
      svg += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"10\" fill=\"#555555\"{}>{}</text>\n",
                         num(left_of ? px(mx) - 3 : px(mx) + 3), num(left_of ? top + 23 : top + 11),
                         left_of ? " text-anchor=\"end\"" : "", html_escape(m.label));
  }
  // Reference values (a paper's peaks): dashed horizontal lines labelled at the right.
  for (const auto& rline : plot.references) {
    const double ry = plot.log_y ? std::log10(rline.y) : rline.y;
    if (ry < ay.lo || ry > ay.hi) continue;
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{2}\" x2=\"{1}\" y2=\"{2}\" stroke=\"{3}\" "
        "stroke-width=\"1.2\" stroke-dasharray=\"6 3\"/><text x=\"{1}\" y=\"{4}\" "
        "text-anchor=\"end\" font-size=\"10\" fill=\"{3}\">{5}</text>\n",
        num(left), num(left + pw), num(py(ry)), colour(rline.colour), num(py(ry) - 3),
        html_escape(rline.label));
  }
  // Peak markers: a ring at the sample that decides the series' peak, with its value.
  // Labels already written, as boxes in px: a second series peaking at the same place (two
  // schemes' envelopes at the deck's end) moves its value off the first one's.
  struct Box {
    double x0, x1, y0, y1;
  };
  std::vector<Box> placed;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const auto& s = plot.series[i];
    if (s.peak == 0 || data[i].y.empty()) continue;
    std::size_t k = 0;
    for (std::size_t j = 1; j < data[i].y.size(); ++j) {
      const bool better = s.peak < 0 ? data[i].y[j] < data[i].y[k]
                                     : std::abs(data[i].y[j]) > std::abs(data[i].y[k]);
      if (better) k = j;
    }
    const double vx = px(data[i].x[k]), vy = py(data[i].y[k]);
    const double shown = plot.log_y ? std::pow(10.0, data[i].y[k]) : data[i].y[k];
    const std::string value = fmt::format("{:.3g}", shown);
    // The value beside the ring, kept inside the plot area: left of the ring near the right
    // edge (a peak at the deck's end), above it near the bottom, below it near the top.
    const bool flip_x = vx + 50 > left + pw;
    const double tx = flip_x ? vx - 6 : vx + 6;
    double ty = vy + (data[i].y[k] < 0 ? 14 : -6);
    if (ty > top + ph - 2) ty = vy - 6;
    if (ty < top + 12) ty = vy + 14;
    // 11 px bold digits are about 7 px wide; the box spans the digits' height and descent
    // (13 px), a pixel less than the 14 px a moved label steps, so that labels a step apart
    // never count as overlapping.
    const double text_w = 7.0 * static_cast<double>(value.size());
    auto box_at = [&](double y) {
      return flip_x ? Box{tx - text_w, tx, y - 10, y + 3} : Box{tx, tx + text_w, y - 10, y + 3};
    };
    auto free_at = [&](double y) {
      const Box b = box_at(y);
      for (const Box& o : placed)
        if (b.x0 < o.x1 && o.x0 < b.x1 && b.y0 < o.y1 && o.y0 < b.y1) return false;
      return true;
    };
    // Away from the ring first (down for a minimum, up for a maximum), then the other way,
    // one line at a time, inside the plot area; failing both, the first place.
    auto inside = [&](double y) { return y >= top + 12 && y <= top + ph - 2; };
    const double away = data[i].y[k] < 0 ? 14.0 : -14.0;
    const double first = ty;
    const int steps = 2 * static_cast<int>(placed.size()) + 2;
    for (int step = 1; !free_at(ty) && step <= steps; ++step) {
      const double down = first + away * step, up = first - away * step;
      if (inside(down) && free_at(down))
        ty = down;
      else if (inside(up) && free_at(up))
        ty = up;
    }
    placed.push_back(box_at(ty));
    svg += fmt::format(
        "<circle cx=\"{}\" cy=\"{}\" r=\"4\" fill=\"none\" stroke=\"{}\" "
        "stroke-width=\"1.8\"/><text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"{}\" "
        "font-weight=\"bold\"{}>{}</text>\n",
        num(vx), num(vy), s.stroke.empty() ? colour(s.colour) : s.stroke, num(tx), num(ty),
        s.stroke.empty() ? colour(s.colour) : s.stroke, flip_x ? " text-anchor=\"end\"" : "",
        value);
  }

  // Frame, ticks and labels.
  svg += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333333\" "
      "stroke-width=\"1\"/>\n",
      num(left), num(top), num(pw), num(ph));
  svg += "<g fill=\"#222222\">";
  for (std::size_t i = 0; i < ax.major.size(); ++i) {
    const double x = px(ax.major[i]);
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#333333\"/>"
        "<text x=\"{0}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>",
        num(x), num(top + ph), num(top + ph + 5), num(top + ph + 18), tick_text(ax.labels[i]));
  }
  for (std::size_t i = 0; i < ay.major.size(); ++i) {
    const double y = py(ay.major[i]);
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"#333333\"/>"
        "<text x=\"{3}\" y=\"{4}\" text-anchor=\"end\">{5}</text>",
        num(left - 5), num(y), num(left), num(left - 8), num(y + 4), tick_text(ay.labels[i]));
  }
  svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", num(left + pw / 2),
                     num(height - 8), html_escape(plot.x_label));
  svg += fmt::format(
      "<text transform=\"translate(14 {}) rotate(-90)\" text-anchor=\"middle\">{}</text>",
      num(top + ph / 2), html_escape(plot.y_label));
  svg += "</g>\n";

  // Legend above the plot area, so it never hides data.
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const auto& s = plot.series[i];
    if (!s.in_legend) continue;
    const double x = legend_pos[i].first;
    const double y = 10 + legend_pos[i].second * 18 + 8;
    const char* dash = dash_pattern(s.dash);
    svg += fmt::format(
        "<g class=\"legend-item\"><line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" "
        "stroke-width=\"{}\"{}/><text x=\"{}\" y=\"{}\" fill=\"#222222\">{}</text></g>\n",
        num(x), num(y), num(x + 24), num(y), s.stroke.empty() ? colour(s.colour) : s.stroke,
        std::max(2.0, s.width),
        *dash ? fmt::format(" stroke-dasharray=\"{}\"", dash) : std::string(), num(x + 30),
        num(y + 4), html_escape(s.label));
  }
  svg += "</svg>\n";
  return svg;
}

std::string render_bar_chart(const BarChart& chart) {
  Range r;
  r.add(0);
  for (const auto& row : chart.rows) {
    r.add(row.value - row.spread);
    r.add(row.value + row.spread);
    for (double s : row.samples) r.add(s);
    if (row.has_reference) r.add(row.reference);
  }
  LinearAxis a = nice_axis(r.lo, r.hi, 6);
  double label_w = 0;
  std::vector<std::string> labels;
  for (const auto& row : chart.rows) {
    std::string l = row.label;
    // Very long names are cut so the bars keep most of the width.
    if (l.size() > 40) l = l.substr(0, 38) + "...";
    label_w = std::max(label_w, text_width(l));
    labels.push_back(std::move(l));
  }
  // Rows are laid out top to bottom; a group heading takes a row of its own.
  const double row_h = 24, head_h = 20;
  bool any_reference = false;
  for (const auto& row : chart.rows) any_reference = any_reference || row.has_reference;
  const double top = any_reference && !chart.reference_label.empty() ? 28 : 10;
  std::vector<double> yc(chart.rows.size());
  std::vector<bool> heading(chart.rows.size(), false);
  double y = top;
  for (std::size_t i = 0; i < chart.rows.size(); ++i) {
    if (!chart.rows[i].group.empty() &&
        (i == 0 || chart.rows[i].group != chart.rows[i - 1].group)) {
      heading[i] = true;
      y += head_h;
    }
    yc[i] = y + row_h / 2;
    y += row_h;
  }
  const double width = chart.width;
  const double left = label_w + 16;
  const double right = 150;
  const double bottom = 46;
  const double ph = std::max(y - top, row_h);
  const double height = top + ph + bottom;
  const double pw = width - left - right;
  auto px = [&](double v) { return left + (v - a.lo) / (a.hi - a.lo) * pw; };

  std::string svg = fmt::format(
      "<svg class=\"chart\" viewBox=\"0 0 {} {}\" width=\"{}\" height=\"{}\" role=\"img\" "
      "font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"{}\">\n",
      width, num(height), width, num(height), kFont);
  if (!chart.title.empty()) svg += "<title>" + html_escape(chart.title) + "</title>\n";
  svg += "<g stroke=\"#c8c8c8\" stroke-width=\"0.8\">";
  for (double t : a.ticks)
    svg += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\"/>", num(px(t)), num(top),
                       num(top + ph));
  svg += "</g>\n";
  if (any_reference && !chart.reference_label.empty())
    svg += fmt::format(
        "<g><line x1=\"{0}\" y1=\"8\" x2=\"{0}\" y2=\"22\" stroke=\"#222222\" "
        "stroke-width=\"2.5\"/>"
        "<text x=\"{1}\" y=\"19\" fill=\"#222222\">{2}</text></g>\n",
        num(left + 4), num(left + 12), html_escape(chart.reference_label));
  for (std::size_t i = 0; i < chart.rows.size(); ++i) {
    const auto& row = chart.rows[i];
    const double c = yc[i];
    if (heading[i])
      svg +=
          fmt::format("<text x=\"{}\" y=\"{}\" font-weight=\"bold\" fill=\"#222222\">{}</text>\n",
                      num(8), num(c - row_h / 2 - 5), html_escape(row.group));
    const double x0 = px(0), x1 = px(row.value);
    svg += fmt::format(
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" fill-opacity=\"{}\" "
        "stroke=\"{}\"/>",
        num(std::min(x0, x1)), num(c - 8), num(std::abs(x1 - x0)), 16, colour(row.colour),
        row.opacity, colour(row.colour));
    if (row.spread > 0) {
      const double e0 = px(row.value - row.spread), e1 = px(row.value + row.spread);
      svg += fmt::format(
          "<g stroke=\"#222222\" stroke-width=\"1.4\"><line x1=\"{0}\" y1=\"{2}\" x2=\"{1}\" "
          "y2=\"{2}\"/><line x1=\"{0}\" y1=\"{3}\" x2=\"{0}\" y2=\"{4}\"/><line x1=\"{1}\" "
          "y1=\"{3}\" x2=\"{1}\" y2=\"{4}\"/></g>",
          num(e0), num(e1), num(c), num(c - 6), num(c + 6));
    }
    for (std::size_t k = 0; k < row.samples.size(); ++k) {
      const bool hl = static_cast<int>(k) == row.highlight;
      svg +=
          hl ? fmt::format(
                   "<circle cx=\"{}\" cy=\"{}\" r=\"4.5\" fill=\"#ffffff\" stroke=\"#222222\" "
                   "stroke-width=\"1.8\"/>",
                   num(px(row.samples[k])), num(c))
             : fmt::format(
                   "<circle cx=\"{}\" cy=\"{}\" r=\"2.2\" fill=\"#222222\" fill-opacity=\"0.6\"/>",
                   num(px(row.samples[k])), num(c));
    }
    if (row.has_reference)
      svg += fmt::format(
          "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#222222\" "
          "stroke-width=\"2.5\"/>",
          num(px(row.reference)), num(c - 11), num(c + 11));
    svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#222222\">{}</text>",
                       num(left - 8), num(c + 4), html_escape(labels[i]));
    const std::string value = row.spread > 0
                                  ? fmt::format("{:.4g} \u00b1 {:.2g}", row.value, row.spread)
                                  : fmt::format("{:.4g}", row.value);
    svg += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#222222\">{}</text>\n", num(left + pw + 8),
                       num(c + 4), html_escape(value));
  }
  svg += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333333\"/>\n",
      num(left), num(top), num(pw), num(ph));
  svg += fmt::format(
      "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#555555\" "
      "stroke-width=\"1.2\"/>\n",
      num(px(0)), num(top), num(top + ph));
  svg += "<g fill=\"#222222\">";
  for (double t : a.ticks)
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#333333\"/><text x=\"{0}\" "
        "y=\"{3}\" text-anchor=\"middle\">{4}</text>",
        num(px(t)), num(top + ph), num(top + ph + 5), num(top + ph + 18),
        html_escape(format_tick(t, a.step)));
  svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text></g>\n",
                     num(left + pw / 2), num(height - 8), html_escape(chart.value_label));
  svg += "</svg>\n";
  return svg;
}

}  // namespace vbi::report
