#include "framefield/imageio/png_io.h"

#include <png.h>

#include <cstdio>
#include <utility>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"

namespace framefield {
namespace {

struct PngWriter {
  FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngWriter() {
    if (png) png_destroy_write_struct(&png, info ? &info : nullptr);
    if (file) std::fclose(file);
  }
};

// libpng reports errors by longjmp by default; turn them into a flag instead.
[[noreturn]] void on_png_error(png_structp png, png_const_charp) {
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

}  // namespace

void write_png(const std::string& path, const Image& image) {
  if (image.empty()) throw InvalidInput("write_png: image is empty (" + path + ")");
  if (image.type == PixelType::f32)
    throw InvalidInput("write_png: image type f32 is not supported (" + path + ")");
  if (image.channels < 1 || image.channels > 4)
    throw InvalidInput("write_png: image must have 1 to 4 channels (" + path + ")");
  const int bpc = bytes_per_channel(image.type);
  const size_t row_bytes = static_cast<size_t>(image.width) * image.channels * bpc;
  if (image.data.size() != row_bytes * static_cast<size_t>(image.height))
    throw InvalidInput("write_png: image data size does not match its header (" + path + ")");

  // 16-bit PNG rows are big-endian.
  std::vector<std::uint8_t> swapped;
  const std::uint8_t* data = image.data.data();
  if (bpc == 2) {
    swapped = image.data;
    for (size_t i = 0; i + 1 < swapped.size(); i += 2) std::swap(swapped[i], swapped[i + 1]);
    data = swapped.data();
  }

  StagedFile staged(path);
  volatile bool ok = false;
  {
    PngWriter w;
    w.file = std::fopen(staged.path().c_str(), "wb");
    if (!w.file) throw IoError("write_png: cannot open " + path + " for writing");
    w.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, on_png_error, on_png_warning);
    if (w.png) w.info = png_create_info_struct(w.png);
    if (w.png && w.info && setjmp(png_jmpbuf(w.png)) == 0) {
      static const int kColour[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                     PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
      png_init_io(w.png, w.file);
      png_set_IHDR(w.png, w.info, static_cast<png_uint_32>(image.width),
                   static_cast<png_uint_32>(image.height), 8 * bpc, kColour[image.channels],
                   PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
      png_write_info(w.png, w.info);
      for (std::int64_t y = 0; y < image.height; ++y)
        png_write_row(w.png, const_cast<png_bytep>(data + static_cast<size_t>(y) * row_bytes));
      png_write_end(w.png, nullptr);
      ok = true;
    }
    if (ok && std::fflush(w.file) != 0) ok = false;
  }
  if (!ok) throw IoError("write_png: failed to write " + path);  // ~StagedFile removes it
  staged.commit();
}

}  // namespace framefield
