#pragma once
// Small HTML building blocks for the report: escaping, number formats, tables, figures.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vbi::report {

/// Text for HTML content or attribute values (vbi::html_escape).
std::string esc(std::string_view text);
/// Escaped text in <code>.
std::string code(std::string_view text);
/// Four significant digits, fixed notation for ordinary magnitudes, a x 10^k form otherwise;
/// whole numbers below 10^7 (counts) without decimals.
std::string num(double v);
/// num(), or "" when absent.
std::string num_opt(std::optional<double> v);
/// One decimal with an explicit sign ("+6.0", "-0.7"); values that round to zero print "0.0".
std::string signed1(double v);
/// A percentage with one decimal, e.g. "18.5%".
std::string pct(double v);

/// A table whose cells are already HTML; numeric columns are right-aligned. Header
/// cells carry scope="col"; the first cell of each row is its header (scope="row").
class Table {
 public:
  explicit Table(std::vector<std::string> head_html, bool wide = false)
      : head_(std::move(head_html)), wide_(wide) {}
  void row(std::vector<std::string> cells_html, std::vector<bool> numeric = {});
  /// The <caption> (HTML), which names the table for screen readers and in print.
  Table& caption(std::string html) {
    caption_ = std::move(html);
    return *this;
  }
  std::size_t rows() const { return rows_.size(); }
  std::string html() const;

 private:
  std::vector<std::string> head_;
  std::vector<std::string> rows_;
  std::string caption_;
  bool wide_;
};

/// <figure id=...> around `body` with a caption (already HTML) and extra attributes.
/// The chart is wrapped so that it keeps a minimum width and scrolls on narrow screens.
std::string figure(const std::string& id, const std::string& body, const std::string& caption_html,
                   const std::string& attributes = {});

/// A colour swatch and a case label, in the case's chart colour.
std::string swatch(int colour_index);

}  // namespace vbi::report
