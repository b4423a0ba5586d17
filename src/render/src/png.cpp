#include "vbi/render/png.h"

#include <fmt/format.h>
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <memory>
#include <system_error>

#include "vbi/core/atomic_file.h"
#include "vbi/core/error.h"

namespace vbi::render {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors by longjmp; these functions keep only trivially destructible
// locals between setjmp and the libpng calls, so the jump skips no destructor.
bool encode(std::FILE* file, const Image& image, png_bytep* rows, char* message) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    std::snprintf(message, 128, "libpng failed while encoding");
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  // Frames are many and large, and ffmpeg reads them once: favour speed. Measured on the
  // arch study's 960x540 frame (bench_render BM_ArchPng, CPU per frame): level 3 with the
  // Sub and Up filters tried per row 11.0 ms, 138 kB; level 1 with Sub alone 7.5 ms,
  // 153 kB; level 1 with Up 8.1 ms, 159 kB; Z_RLE 9.9 ms, 241 kB; RGB (below) at level 1 with
  // Sub 6.7 ms, 135 kB.
  png_set_compression_level(png, 1);
  png_set_filter(png, 0, PNG_FILTER_SUB);
  // An opaque image (every rendered frame) is stored as RGB: a quarter fewer bytes to
  // filter and deflate (libpng drops the filler byte of each pixel as it writes).
  bool opaque = true;
  for (std::size_t i = 3; i < image.rgba.size() && opaque; i += 4) opaque = image.rgba[i] == 255;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8,
               opaque ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (opaque) png_set_filler(png, 0, PNG_FILLER_AFTER);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool decode_header(png_structp png, png_infop info, std::FILE* file, png_uint_32* w,
                   png_uint_32* h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_read_info(png, info);
  *w = png_get_image_width(png, info);
  *h = png_get_image_height(png, info);
  const int type = png_get_color_type(png, info);
  if (png_get_bit_depth(png, info) == 16) png_set_strip_16(png);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  if (type == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8)
    png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (!(type & PNG_COLOR_MASK_ALPHA)) png_set_filler(png, 0xFF, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  return true;
}

bool decode_rows(png_structp png, png_infop info, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

}  // namespace

void write_png(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw Error(fmt::format("cannot write {}: image is empty or inconsistent", path.string()));
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec)
      throw Error(
          fmt::format("cannot create folder {}: {}", path.parent_path().string(), ec.message()));
  }
  const auto temp = temp_name_for(path);
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y)
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.pixel(0, y));
  char message[128] = "cannot open for writing";
  bool ok = false;
  {
    FilePtr file(std::fopen(temp.c_str(), "wb"));
    if (file) ok = encode(file.get(), image, rows.data(), message);
    if (ok && std::fflush(file.get()) != 0) {
      ok = false;
      std::snprintf(message, sizeof message, "write error (disk full?)");
    }
    if (file && std::fclose(file.release()) != 0 && ok) {
      ok = false;
      std::snprintf(message, sizeof message, "write error on close");
    }
  }
  if (!ok) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw Error(fmt::format("cannot write PNG {}: {}", path.string(), message));
  }
  commit_temp_file(temp, path);
}

Image read_png(const std::filesystem::path& path) {
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) throw InputError(fmt::format("cannot open PNG {}", path.string()));
  unsigned char signature[8] = {};
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0)
    throw InputError(fmt::format("{} is not a PNG file", path.string()));
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw Error("libpng: out of memory");
  }
  png_set_sig_bytes(png, 8);
  png_uint_32 w = 0, h = 0;
  Image image;
  bool ok = decode_header(png, info, file.get(), &w, &h);
  if (ok && png_get_rowbytes(png, info) != static_cast<std::size_t>(w) * 4) ok = false;
  if (ok) {
    image = Image(static_cast<int>(w), static_cast<int>(h));
    std::vector<png_bytep> rows(h);
    for (png_uint_32 y = 0; y < h; ++y) rows[y] = image.pixel(0, static_cast<int>(y));
    ok = decode_rows(png, info, rows.data());
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) throw InputError(fmt::format("{} is a damaged or unsupported PNG", path.string()));
  return image;
}

}  // namespace vbi::render
