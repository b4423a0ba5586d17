// Stills and animations: thumbnails embedded as data: URIs, full images and videos
// linked beside the report.
#include "media.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "html.h"
#include "sections.h"
#include "thumbnail.h"
#include "vbi/report/base64.h"

namespace vbi::report {

namespace fs = std::filesystem;

namespace {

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

std::optional<Image> load_still(Results& r, const std::string& rel, const std::string& what) {
  auto p = r.inside(rel, what);
  if (!p) return std::nullopt;
  if (!fs::exists(*p)) {
    r.note(fmt::format("{}: '{}' is missing", what, rel));
    return std::nullopt;
  }
  auto img = read_png(*p);
  if (!img) r.note(fmt::format("{}: '{}' is not a readable PNG image; not shown", what, rel));
  return img;
}

std::string data_uri(const Encoded& e) {
  return fmt::format("data:{};base64,{}", e.mime, base64_encode(e.bytes));
}

/// "three-quarter" from "stills/original-three-quarter.png" for case "original".
std::string view_name(const std::string& rel, const std::string& case_name) {
  std::string stem = fs::path(rel).stem().string();
  if (stem.rfind(case_name + "-", 0) == 0) stem = stem.substr(case_name.size() + 1);
  std::replace(stem.begin(), stem.end(), '-', ' ');
  return stem;
}

}  // namespace

std::string thumbnail_uri(Results& r, const std::string& rel, const std::string& what,
                          int max_width) {
  const std::string key = fmt::format("{}@{}", rel, max_width);
  if (auto it = r.thumbnails.find(key); it != r.thumbnails.end()) return it->second;
  std::string uri;
  if (auto img = load_still(r, rel, what))
    uri = data_uri(encode_thumbnail(downscale(*img, max_width)));
  r.thumbnails[key] = uri;
  return uri;
}

std::string poster_uri(Results& r, const std::vector<std::string>& stills) {
  std::vector<Image> images;
  for (const auto& s : stills)
    if (auto img = load_still(r, s, "poster")) images.push_back(downscale(*img, 480));
  if (images.empty()) return {};
  return data_uri(encode_thumbnail(downscale(side_by_side(images), 720), 75));
}

std::string still_figure(Results& r, const Case& c, std::size_t i, const std::string& id_prefix) {
  const auto stills = c.json["stills"].strings();
  if (i >= stills.size()) return {};
  const std::string& rel = stills[i];
  const std::string uri = thumbnail_uri(r, rel, c.json["stills"].at(i).path());
  if (uri.empty()) return {};
  const std::string view = view_name(rel, c.name);
  return fmt::format(
      "<figure class=\"still\" id=\"{}-{}-{}\"><a href=\"{}\"><img src=\"{}\" "
      "alt=\"{}, {} view of the deformed bridge (deflection magnified)\" loading=\"lazy\"></a>"
      "<figcaption>{}{}, {} (<a href=\"{}\">full image</a>)</figcaption></figure>\n",
      id_prefix, slug(c.name), i + 1, esc(relative_url(rel)), uri, esc(c.label), esc(view),
      swatch(r.colour_of(c.name)), esc(c.label), esc(view), esc(relative_url(rel)));
}

std::string video_element(Results& r, const std::string& rel, const std::string& what,
                          const std::string& poster) {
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
      "<video controls preload=\"none\"{} src=\"{}\">The animation is the file "
      "<code>{}</code> beside this report.</video>\n",
      poster.empty() ? std::string() : fmt::format(" poster=\"{}\"", poster),
      esc(relative_url(rel)), esc(rel));
}

std::string side_by_side_figure(Results& r, const std::string& id) {
  auto sbs = r.root["side_by_side"].string();
  if (!sbs) return {};
  std::vector<std::string> stills;
  std::vector<std::string> labels;
  for (const auto& name : r.root["side_by_side_cases"].strings()) {
    const Case* c = r.find_case(name);
    if (!c) continue;
    labels.push_back(c->label);
    auto s = c->json["stills"].strings();
    if (!s.empty()) stills.push_back(s.front());
  }
  std::string list;
  for (std::size_t i = 0; i < labels.size(); ++i)
    list += (i ? (i + 1 == labels.size() ? " and " : ", ") : "") + esc(labels[i]);
  // The renderer's own poster (a frame at the peak) when it wrote one and it is there (a
  // gallery copies only the files the report links), else the cases' first stills side by
  // side: never a black box.
  std::string poster;
  if (auto p = r.root["side_by_side_poster"].string()) poster = poster_uri(r, {*p});
  if (poster.empty()) poster = poster_uri(r, stills);
  std::string h = fmt::format("<figure class=\"animation\" id=\"{}\">", id);
  h += video_element(r, *sbs, "side_by_side", poster);
  h += fmt::format("<figcaption>{} side by side (<code>{}</code>).</figcaption></figure>\n",
                   list.empty() ? std::string("All cases") : list, esc(*sbs));
  return h;
}

std::string section_media(Results& r) {
  std::string stills, videos;
  for (const auto& c : r.cases) {
    const auto names = c.json["stills"].strings();
    for (std::size_t i = 0; i < names.size(); ++i) stills += still_figure(r, c, i);
    if (auto anim = c.json["animation"].string()) {
      videos += fmt::format("<figure class=\"animation\" id=\"animation-{}\">", slug(c.name));
      std::string poster;
      if (auto p = c.json["poster"].string()) poster = poster_uri(r, {*p});
      if (poster.empty() && !names.empty()) poster = poster_uri(r, {names.front()});
      videos += video_element(r, *anim, c.json["animation"].path(), poster);
      std::string preview;
      // The animated preview is linked, not embedded: it is large and its text unreadable
      // at thumbnail size; the poster stands in for it.
      if (auto pv = c.json["preview"].string())
        if (auto p = r.inside(*pv, c.json["preview"].path()); p && fs::exists(*p))
          preview = fmt::format("; <a href=\"{}\">animated preview</a>", esc(relative_url(*pv)));
      videos += fmt::format(
          "<figcaption>{}Animation of {} (<code>{}</code>){}.</figcaption>"
          "</figure>\n",
          swatch(r.colour_of(c.name)), esc(c.label), esc(*anim), preview);
    }
  }
  std::string h;
  if (!stills.empty())
    h += "<p>Thumbnails; each links to the full image beside this report.</p>\n"
         "<div class=\"stills\">" +
         stills + "</div>\n";
  h += "<div class=\"videos\">" + videos + side_by_side_figure(r) + "</div>\n";
  return h;
}

}  // namespace vbi::report
