// Stills and animations: stills embedded as data: URIs, videos referenced beside the
// report. Every file is read through Results::inside, so nothing outside DIR is embedded.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "html.h"
#include "sections.h"
#include "vbi/report/base64.h"

namespace vbi::report {

namespace fs = std::filesystem;

namespace {

std::string mime_of(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".webp") return "image/webp";
  if (ext == ".gif") return "image/gif";
  if (ext == ".svg") return "image/svg+xml";
  return {};
}

/// A data: URI of an image file inside DIR, or "" (with a note) when it cannot be embedded.
std::string data_uri(Results& r, const std::string& rel, const std::string& what) {
  auto p = r.inside(rel, what);
  if (!p) return {};
  const std::string mime = mime_of(*p);
  if (mime.empty()) {
    r.note(fmt::format("{}: '{}' is not a PNG, JPEG, WebP or GIF image; not embedded", what, rel));
    return {};
  }
  std::ifstream in(*p, std::ios::binary);
  if (!in) {
    r.note(fmt::format("{}: '{}' is missing", what, rel));
    return {};
  }
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return fmt::format("data:{};base64,{}", mime, base64_encode(bytes.str()));
}

/// A relative URL for a file inside DIR: each byte outside the unreserved set percent-encoded.
std::string relative_url(const std::string& rel) {
  std::string out;
  for (unsigned char c : rel) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/')
      out += static_cast<char>(c);
    else
      out += fmt::format("%{:02X}", c);
  }
  return out;
}

std::string video_element(Results& r, const std::string& rel, const std::string& what) {
  auto p = r.inside(rel, what);
  if (!p) return {};
  if (!fs::exists(*p)) {
    r.note(fmt::format("{}: '{}' is missing beside the report", what, rel));
    return fmt::format(
        "<p class=\"missing\">The animation <code>{}</code> is not beside this "
        "report.</p>\n",
        esc(rel));
  }
  return fmt::format(
      "<video controls preload=\"metadata\" src=\"{}\">The animation is the file "
      "<code>{}</code> beside this report.</video>\n",
      esc(relative_url(rel)), esc(rel));
}

}  // namespace

std::string section_media(Results& r) {
  std::string h;
  for (const auto& c : r.cases) {
    auto stills = c.json["stills"].strings();
    for (std::size_t i = 0; i < stills.size(); ++i) {
      std::string uri = data_uri(r, stills[i], c.json["stills"].at(i).path());
      if (uri.empty()) continue;
      h += fmt::format(
          "<figure class=\"still\" id=\"still-{}-{}\"><img src=\"{}\" alt=\"Still of {}\">"
          "<figcaption>{} ({})</figcaption></figure>\n",
          slug(c.name), i + 1, uri, esc(c.label), esc(c.label), esc(stills[i]));
    }
    std::string preview;
    if (auto pv = c.json["preview"].string()) preview = data_uri(r, *pv, c.json["preview"].path());
    if (auto anim = c.json["animation"].string()) {
      h += fmt::format("<figure class=\"animation\" id=\"animation-{}\">", slug(c.name));
      // The preview is shown once as an image (it also stands in for the video in print),
      // not again as the video poster, so a large animated preview is embedded only once.
      h += video_element(r, *anim, c.json["animation"].path());
      if (!preview.empty())
        h += fmt::format("<img class=\"preview\" src=\"{}\" alt=\"Animated preview of {}\">",
                         preview, esc(c.label));
      h += fmt::format("<figcaption>Animation of {} (<code>{}</code>).</figcaption></figure>\n",
                       esc(c.label), esc(*anim));
    } else if (!preview.empty()) {
      h += fmt::format(
          "<figure class=\"animation\"><img class=\"preview\" src=\"{}\" alt=\"Animated "
          "preview of {}\"><figcaption>Preview of {}.</figcaption></figure>\n",
          preview, esc(c.label), esc(c.label));
    }
  }
  if (auto sbs = r.root["side_by_side"].string()) {
    h += "<figure class=\"animation\" id=\"animation-side-by-side\">";
    h += video_element(r, *sbs, "side_by_side");
    h += fmt::format(
        "<figcaption>All cases side by side (<code>{}</code>).</figcaption></figure>\n", esc(*sbs));
  }
  return h;
}

}  // namespace vbi::report
