#include "html.h"

#include <fmt/format.h>

#include <cmath>

#include "vbi/core/text.h"
#include "vbi/report/svg_plot.h"

namespace vbi::report {

std::string esc(std::string_view text) { return html_escape(text); }

std::string code(std::string_view text) { return "<code>" + html_escape(text) + "</code>"; }

std::string num(double v) {
  if (!std::isfinite(v)) return "\u2013";
  if (v == 0) return "0";
  const double a = std::abs(v);
  if (a < 1e7 && v == std::round(v)) return fmt::format("{:.0f}", v);
  if (a >= 1e-3 && a < 1e6) {
    const int digits = static_cast<int>(std::floor(std::log10(a)));
    const int decimals = std::max(0, 3 - digits);
    return fmt::format("{:.{}f}", v, decimals);
  }
  const int k = static_cast<int>(std::floor(std::log10(a)));
  const double m = v / std::pow(10.0, k);
  return fmt::format("{:.3f}\u00d710<sup>{}</sup>", m, k);
}

std::string num_opt(std::optional<double> v) { return v ? num(*v) : std::string(); }

std::string signed1(double v) {
  if (std::abs(v) < 0.05) return "0.0";
  return fmt::format("{:+.1f}", v);
}

std::string pct(double v) { return fmt::format("{:.1f}%", v); }

void Table::row(std::vector<std::string> cells, std::vector<bool> numeric) {
  std::string r = "<tr>";
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const bool n = i < numeric.size() && numeric[i];
    const char* tag = i == 0 ? "th" : "td";
    r += fmt::format("<{}{}{}>", tag, i == 0 ? " scope=\"row\"" : "", n ? " class=\"num\"" : "");
    r += cells[i];
    r += fmt::format("</{}>", tag);
  }
  rows_.push_back(r + "</tr>\n");
}

std::string Table::html() const {
  std::string h = wide_ ? "<div class=\"table-wrap\"><table class=\"wide\">\n"
                        : "<div class=\"table-wrap\"><table>\n";
  if (!caption_.empty()) h += "<caption>" + caption_ + "</caption>\n";
  h += "<thead><tr>";
  for (const auto& c : head_) h += "<th scope=\"col\">" + c + "</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (const auto& r : rows_) h += r;
  return h + "</tbody></table></div>\n";
}

std::string figure(const std::string& id, const std::string& body, const std::string& caption,
                   const std::string& attributes) {
  return fmt::format(
      "<figure class=\"plot\" id=\"{}\"{}>\n<div class=\"chart-wrap\">{}</div><figcaption>{}"
      "</figcaption></figure>\n",
      esc(id), attributes, body, caption);
}

std::string swatch(int colour_index) {
  const auto& p = palette();
  return fmt::format("<span class=\"swatch\" style=\"background:{}\"></span>",
                     p[static_cast<std::size_t>(std::abs(colour_index)) % p.size()]);
}

}  // namespace vbi::report
