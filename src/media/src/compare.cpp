#include "vbi/media/compare.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "vbi/core/atomic_file.h"
#include "vbi/core/error.h"
#include "vbi/render/image.h"
#include "vbi/render/png.h"

namespace vbi::media {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> comparable_images(const fs::path& results) {
  std::vector<std::string> out;
  for (const char* sub : {"frames", "stills", "animation"}) {
    const fs::path dir = results / sub;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    // Symlinks are not followed: a results folder is compared as it was written.
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
         it.increment(ec)) {
      if (!it->is_regular_file() || it->path().extension() != ".png") continue;
      const std::string name = it->path().filename().string();
      if (!name.empty() && name.front() == '.') continue;  // temporaries of a killed run
      out.push_back(fs::relative(it->path(), results).generic_string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string first_missing(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  for (const auto& p : a)
    if (!std::binary_search(b.begin(), b.end(), p)) return p;
  return {};
}

}  // namespace

CompareReport compare_results(const fs::path& ref, const fs::path& fresh, const fs::path& out,
                              const CompareTolerance& tol) {
  for (const auto* dir : {&ref, &fresh})
    if (!fs::is_directory(*dir))
      throw InputError(fmt::format("{}: not a results folder", dir->string()));
  if (tol.channel < 0 || tol.channel > 255)
    throw InputError(fmt::format("--channel-tolerance: expected 0..255, got {}", tol.channel));
  if (!(tol.share >= 0 && tol.share <= 1))
    throw InputError(fmt::format("--share-tolerance: expected 0..1, got {}", tol.share));
  const auto a = comparable_images(ref), b = comparable_images(fresh);
  if (a.empty()) throw InputError(fmt::format("{}: no frames or stills to compare", ref.string()));
  if (auto m = first_missing(a, b); !m.empty())
    throw InputError(fmt::format("{}: missing {} (present in {}); {} images against {}",
                                 fresh.string(), m, ref.string(), b.size(), a.size()));
  if (auto m = first_missing(b, a); !m.empty())
    throw InputError(fmt::format("{}: missing {} (present in {}); {} images against {}",
                                 ref.string(), m, fresh.string(), a.size(), b.size()));

  CompareReport report;
  report.images.resize(a.size());
  std::vector<std::string> errors(a.size());
  tbb::parallel_for(std::size_t{0}, a.size(), [&](std::size_t i) {
    auto& c = report.images[i];
    c.path = a[i];
    try {
      const render::Image x = render::read_png(ref / a[i]);
      const render::Image y = render::read_png(fresh / a[i]);
      const auto d = render::compare_images(y, x, tol.channel);
      c.same_size = d.same_size;
      c.largest_channel_difference = d.largest_channel_difference;
      c.failing_share = d.differing_share;
      c.passed = d.same_size && d.differing_share <= tol.share;
      if (!c.passed && d.same_size) {
        c.diff = (fs::path("diff") / a[i]).generic_string();
        render::write_png(out / c.diff, render::difference_image(y, x, tol.channel));
      }
    } catch (const InputError& e) {
      errors[i] = e.what();
    }
  });
  for (const auto& e : errors)
    if (!e.empty()) throw InputError(e);

  json images = json::array();
  std::string rows;
  for (const auto& c : report.images) {
    if (!c.passed) ++report.failures;
    json j = {{"path", c.path},
              {"same_size", c.same_size},
              {"largest_channel_difference", c.largest_channel_difference},
              {"failing_share", c.failing_share},
              {"passed", c.passed}};
    if (!c.diff.empty()) j["diff"] = c.diff;
    images.push_back(j);
    if (c.passed) continue;
    auto img = [](const fs::path& p) {
      return fmt::format("<img src=\"{}\" loading=\"lazy\">",
                         html_escape("file://" + fs::absolute(p).generic_string()));
    };
    rows += fmt::format(
        "<tr><td>{}<br>largest difference {} / 255, failing pixels {:.3f} %{}</td>"
        "<td>{}</td><td>{}</td><td>{}</td></tr>\n",
        html_escape(c.path), c.largest_channel_difference, 100 * c.failing_share,
        c.same_size ? "" : " (sizes differ)", img(ref / c.path), img(fresh / c.path),
        c.diff.empty() ? std::string("&mdash;")
                       : fmt::format("<img src=\"{}\" loading=\"lazy\">", html_escape(c.diff)));
  }
  const json summary = {{"reference", fs::absolute(ref).string()},
                        {"new", fs::absolute(fresh).string()},
                        {"tolerance", {{"channel", tol.channel}, {"share", tol.share}}},
                        {"images", report.images.size()},
                        {"failures", report.failures},
                        {"passed", report.failures == 0},
                        {"results", images}};
  write_file_atomic(out / "compare.json", summary.dump(2) + "\n");
  const std::string html = fmt::format(
      "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<title>vbi compare</title><style>body{{font-family:sans-serif;margin:1.5em}}"
      "td{{vertical-align:top;padding:4px}}img{{max-width:30vw}}</style></head><body>\n"
      "<h1>vbi compare</h1><p>{} of {} images outside tolerance (a pixel fails when a "
      "channel differs by more than {}; an image fails when more than {:.3g} % of its pixels "
      "fail).</p><p>reference: {}<br>new: {}</p>\n"
      "{}</body></html>\n",
      report.failures, report.images.size(), tol.channel, 100 * tol.share,
      html_escape(fs::absolute(ref).string()), html_escape(fs::absolute(fresh).string()),
      rows.empty() ? std::string("<p>All images within tolerance.</p>\n")
                   : "<table><tr><th>image</th><th>reference</th><th>new</th><th>difference</th>"
                     "</tr>\n" +
                         rows + "</table>\n");
  write_file_atomic(out / "compare.html", html);
  return report;
}

}  // namespace vbi::media
