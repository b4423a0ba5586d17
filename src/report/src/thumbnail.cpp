#include "thumbnail.h"

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#ifdef VBI_HAVE_JPEG
#include <jpeglib.h>
#endif

namespace vbi::report {

std::optional<Image> read_png(const std::filesystem::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return std::nullopt;
  png.format = PNG_FORMAT_RGB;
  Image img;
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  img.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, img.rgb.data(), 0, nullptr)) {
    png_image_free(&png);
    return std::nullopt;
  }
  return img;
}

Image downscale(const Image& in, int max_width) {
  if (in.width <= max_width || in.width == 0) return in;
  Image out;
  out.width = max_width;
  out.height = std::max(1, static_cast<int>(static_cast<long>(in.height) * max_width / in.width));
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  // Each output pixel averages the input pixels whose centres fall in its footprint.
  for (int y = 0; y < out.height; ++y) {
    const int y0 = y * in.height / out.height,
              y1 = std::max(y0 + 1, (y + 1) * in.height / out.height);
    for (int x = 0; x < out.width; ++x) {
      const int x0 = x * in.width / out.width,
                x1 = std::max(x0 + 1, (x + 1) * in.width / out.width);
      unsigned sum[3] = {0, 0, 0};
      for (int yy = y0; yy < y1; ++yy)
        for (int xx = x0; xx < x1; ++xx)
          for (int c = 0; c < 3; ++c)
            sum[c] += in.rgb[(static_cast<std::size_t>(yy) * in.width + xx) * 3 + c];
      const unsigned n = static_cast<unsigned>((y1 - y0) * (x1 - x0));
      for (int c = 0; c < 3; ++c)
        out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3 + c] =
            static_cast<unsigned char>((sum[c] + n / 2) / n);
    }
  }
  return out;
}

Image side_by_side(const std::vector<Image>& images) {
  Image out;
  if (images.empty()) return out;
  int h = images.front().height;
  for (const auto& im : images) h = std::min(h, im.height);
  std::vector<Image> scaled;
  for (const auto& im : images)
    scaled.push_back(im.height == h ? im : downscale(im, std::max(1, im.width * h / im.height)));
  out.height = h;
  for (const auto& im : scaled) out.width += im.width;
  out.rgb.assign(static_cast<std::size_t>(out.width) * h * 3, 255);
  int x0 = 0;
  for (const auto& im : scaled) {
    for (int y = 0; y < std::min(h, im.height); ++y)
      std::copy_n(&im.rgb[static_cast<std::size_t>(y) * im.width * 3],
                  static_cast<std::size_t>(im.width) * 3,
                  &out.rgb[(static_cast<std::size_t>(y) * out.width + x0) * 3]);
    x0 += im.width;
  }
  return out;
}

Encoded encode_thumbnail(const Image& image, int jpeg_quality) {
#ifdef VBI_HAVE_JPEG
  jpeg_compress_struct cinfo{};
  jpeg_error_mgr jerr{};
  cinfo.err = jpeg_std_error(&jerr);
  jpeg_create_compress(&cinfo);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&cinfo, &buffer, &size);
  cinfo.image_width = static_cast<JDIMENSION>(image.width);
  cinfo.image_height = static_cast<JDIMENSION>(image.height);
  cinfo.input_components = 3;
  cinfo.in_color_space = JCS_RGB;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, jpeg_quality, TRUE);
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(
        &image.rgb[static_cast<std::size_t>(cinfo.next_scanline) * image.width * 3]);
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  Encoded e{std::string(reinterpret_cast<const char*>(buffer), size), "image/jpeg"};
  jpeg_destroy_compress(&cinfo);
  std::free(buffer);
  return e;
#else
  (void)jpeg_quality;
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  png_image_write_to_memory(&png, nullptr, &size, 0, image.rgb.data(), 0, nullptr);
  std::string bytes(size, '\0');
  png_image_write_to_memory(&png, bytes.data(), &size, 0, image.rgb.data(), 0, nullptr);
  bytes.resize(size);
  return {bytes, "image/png"};
#endif
}

}  // namespace vbi::report
