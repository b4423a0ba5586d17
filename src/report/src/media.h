#pragma once
// Stills and animations. Stills are embedded as compressed thumbnails that link to the
// full image beside the report; videos are referenced beside the report with a poster
// thumbnail. Every file is read through Results::inside, so nothing outside DIR is used.
#include <string>
#include <vector>

#include "results.h"

namespace vbi::report {

/// A data: URI of a thumbnail of the PNG still `rel` (inside DIR), or "" (and a note).
std::string thumbnail_uri(Results& r, const std::string& rel, const std::string& what,
                          int max_width = 560);
/// A poster: the thumbnails of `stills` side by side (one still: its thumbnail); "" if none.
std::string poster_uri(Results& r, const std::vector<std::string>& stills);
/// <figure> of one still: thumbnail linking to the full image.
std::string still_figure(Results& r, const Case& c, std::size_t index,
                         const std::string& id_prefix = "still");
/// <video> with a poster, or a note when the file is missing.
std::string video_element(Results& r, const std::string& rel, const std::string& what,
                          const std::string& poster);
/// The side-by-side video of a study with a poster made from its cases' first stills.
std::string side_by_side_figure(Results& r, const std::string& id = "animation-side-by-side");

}  // namespace vbi::report
