#pragma once
// Small compressed images for the report: stills and video posters are embedded as
// thumbnails (JPEG when libjpeg is available, else PNG), linking to the full files.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vbi::report {

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  ///< row-major, 3 bytes per pixel
};

/// An 8-bit RGB copy of a PNG file; nullopt when it is not a readable PNG.
std::optional<Image> read_png(const std::filesystem::path& path);
/// Area-averaged reduction to at most `max_width` pixels wide (never enlarged).
Image downscale(const Image& in, int max_width);
/// Images side by side, each scaled to the height of the lowest.
Image side_by_side(const std::vector<Image>& images);
/// The encoded image and its MIME type ("image/jpeg", or "image/png" without libjpeg).
struct Encoded {
  std::string bytes;
  std::string mime;
};
Encoded encode_thumbnail(const Image& image, int jpeg_quality = 80);

}  // namespace vbi::report
