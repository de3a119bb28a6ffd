#include "framefield/imageio/png_io.h"

#include <png.h>
#include <sys/stat.h>

#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/imageio/pixel_ops.h"

namespace framefield {
namespace {

/// libpng reports errors by longjmp; the message is kept for ours.
struct ErrorSink {
  std::string message;
};

[[noreturn]] void on_error(png_structp png, png_const_charp message) {
  if (auto* sink = static_cast<ErrorSink*>(png_get_error_ptr(png))) sink->message = message;
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

struct File {
  FILE* f = nullptr;
  ~File() {
    if (f) std::fclose(f);
  }
};

struct Reader {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~Reader() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  }
};

struct Writer {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~Writer() {
    if (png) png_destroy_write_struct(&png, info ? &info : nullptr);
  }
};

/// Deflate expands at most about 1032:1; with slack for headers and tiny files, a header whose
/// raw size exceeds this for the file's bytes cannot be backed by them.
bool can_hold(std::uint64_t file_bytes, std::uint64_t raw_bytes) {
  return raw_bytes / 1100 <= file_bytes + 4096;
}

}  // namespace

bool is_png_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".png";
}

std::optional<Image> read_png(const std::string& path, const ImageReadOptions& options) {
  File file;
  file.f = std::fopen(path.c_str(), "rb");
  if (!file.f) throw IoError("cannot read '" + path + "': it cannot be opened");
  struct stat st {};
  if (fstat(fileno(file.f), &st) != 0) throw IoError("cannot read '" + path + "'");
  unsigned char signature[8] = {};
  if (std::fread(signature, 1, 8, file.f) != 8 || png_sig_cmp(signature, 0, 8) != 0)
    throw IoError("cannot read '" + path + "': it is not a PNG file");

  ErrorSink sink;
  Reader r;
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
  if (r.png) r.info = png_create_info_struct(r.png);
  if (!r.png || !r.info) throw IoError("cannot read '" + path + "': out of memory");
  png_uint_32 w = 0, h = 0;
  int depth = 0, colour = 0, interlace = 0;
  png_bytep icc = nullptr;
  png_uint_32 icc_size = 0;
  volatile bool header_ok = false;
  if (setjmp(png_jmpbuf(r.png)) == 0) {
    png_init_io(r.png, file.f);
    png_set_sig_bytes(r.png, 8);
    // Our own limits apply (below); libpng's default 1e6 x 1e6 cap is not the user's.
    png_set_user_limits(r.png, 0x7fffffffL, 0x7fffffffL);
    png_read_info(r.png, r.info);
    png_get_IHDR(r.png, r.info, &w, &h, &depth, &colour, &interlace, nullptr, nullptr);
    png_charp name = nullptr;
    int compression = 0;
    if (png_get_iCCP(r.png, r.info, &name, &compression, &icc, &icc_size) == 0) icc = nullptr;
    header_ok = true;
  }
  if (!header_ok) throw IoError("'" + path + "' is damaged or truncated: " + sink.message);

  // What the general reader turns differently (or may turn: EXIF orientation) is left to it.
  const bool trns = png_get_valid(r.png, r.info, PNG_INFO_tRNS) != 0;
#ifdef PNG_eXIf_SUPPORTED
  const bool exif = png_get_valid(r.png, r.info, PNG_INFO_eXIf) != 0;
#else
  const bool exif = false;
#endif
  const bool palette = colour == PNG_COLOR_TYPE_PALETTE;
  if (exif || (!palette && (trns || depth < 8))) return std::nullopt;

  check_pixel_limit(path, w, h, options);
  int channels = 0;
  switch (colour) {
    case PNG_COLOR_TYPE_GRAY:
      channels = 1;
      break;
    case PNG_COLOR_TYPE_GRAY_ALPHA:
      channels = 2;
      break;
    case PNG_COLOR_TYPE_RGB:
      channels = 3;
      break;
    case PNG_COLOR_TYPE_RGB_ALPHA:
      channels = 4;
      break;
    case PNG_COLOR_TYPE_PALETTE:  // expanded to 8-bit RGB(A)
      channels = trns ? 4 : 3;
      break;
    default:
      return std::nullopt;
  }
  const PixelType type = depth == 16 ? PixelType::u16 : PixelType::u8;  // palettes: 8-bit
  const std::uint64_t row_bytes =
      std::uint64_t{w} * static_cast<std::uint64_t>(channels) * bytes_per_channel(type);
  // The stored rows hold at most as many bytes as the decoded ones (plus a filter byte each).
  if (!can_hold(static_cast<std::uint64_t>(st.st_size), std::uint64_t{h} * (row_bytes + 1))) {
    throw IoError("'" + path + "' is damaged or truncated: its header says " + std::to_string(w) +
                  " x " + std::to_string(h) + " pixels, more than its " +
                  std::to_string(st.st_size) + " bytes can hold");
  }

  if (palette) {
    png_set_palette_to_rgb(r.png);
    if (trns) png_set_tRNS_to_alpha(r.png);
  }
  if (depth == 16) png_set_swap(r.png);  // PNG is big-endian, our u16 native
  if (interlace != PNG_INTERLACE_NONE) png_set_interlace_handling(r.png);

  Image image(w, h, channels, type);
  if (icc && icc_size > 0) image.icc_profile.assign(icc, icc + icc_size);
  std::vector<png_bytep> rows(h);
  for (png_uint_32 y = 0; y < h; ++y) rows[y] = image.data.data() + y * row_bytes;
  volatile bool updated = false;
  if (setjmp(png_jmpbuf(r.png)) == 0) {
    png_read_update_info(r.png, r.info);
    updated = png_get_rowbytes(r.png, r.info) == row_bytes;
  }
  if (!updated) throw IoError("'" + path + "' is damaged or truncated: " + sink.message);
  volatile bool decoded = false;
  if (setjmp(png_jmpbuf(r.png)) == 0) {
    png_read_image(r.png, rows.data());
    png_read_end(r.png, nullptr);
    decoded = true;
  }
  if (!decoded) throw IoError("'" + path + "' is damaged or truncated: " + sink.message);
  return image;
}

bool write_png(const std::string& path, const Image& image) {
  if (image.empty() || image.channels < 1 || image.channels > 4)
    throw InvalidInput("write_png: cannot write a " + std::to_string(image.width) + " x " +
                       std::to_string(image.height) + " image with " +
                       std::to_string(image.channels) + " channels to '" + path + "'");
  if (image.type == PixelType::f32) return false;
  if (image.width > 0x7fffffff || image.height > 0x7fffffff)
    throw IoError("cannot write '" + path + "': " + std::to_string(image.width) + " x " +
                  std::to_string(image.height) + " is too large for PNG");
  const int bpc = bytes_per_channel(image.type);
  const std::size_t row_bytes = static_cast<std::size_t>(image.width) * image.channels * bpc;
  if (image.data.size() != row_bytes * static_cast<std::size_t>(image.height))
    throw InvalidInput("write_png: image data size does not match its header ('" + path + "')");

  StagedFile staged(path);
  ErrorSink sink;
  volatile bool ok = false;
  {
    File file;
    file.f = std::fopen(staged.path().c_str(), "wb");
    if (!file.f) {
      throw IoError("cannot write '" + path + "': the folder does not exist or is not writable");
    }
    Writer w;
    w.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
    if (w.png) w.info = png_create_info_struct(w.png);
    const bool icc = detail::profile_fits(image.icc_profile, image.channels);
    if (w.png && w.info && setjmp(png_jmpbuf(w.png)) == 0) {
      static const int kColour[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                     PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
      png_init_io(w.png, file.f);
      // A profile libpng finds malformed is left out (a warning), not a failed write: the
      // profile is carried, never needed to show the pixels.
      png_set_benign_errors(w.png, 1);
      png_set_IHDR(w.png, w.info, static_cast<png_uint_32>(image.width),
                   static_cast<png_uint_32>(image.height), 8 * bpc, kColour[image.channels],
                   PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
      if (icc) {
        png_set_iCCP(w.png, w.info, "ICC profile", PNG_COMPRESSION_TYPE_BASE,
                     image.icc_profile.data(), static_cast<png_uint_32>(image.icc_profile.size()));
      }
      png_set_compression_level(w.png, 1);
      png_set_filter(w.png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB | PNG_FILTER_UP);
      png_write_info(w.png, w.info);
      if (bpc == 2) png_set_swap(w.png);
      for (std::int64_t y = 0; y < image.height; ++y)
        png_write_row(w.png, image.data.data() + static_cast<std::size_t>(y) * row_bytes);
      png_write_end(w.png, nullptr);
      ok = true;
    }
    if (ok && std::fflush(file.f) != 0) ok = false;
    if (std::fclose(file.f) != 0) ok = false;
    file.f = nullptr;
  }
  if (!ok)  // ~StagedFile removes the temporary file
    throw IoError("cannot write '" + path + "'" + (sink.message.empty() ? "" : ": " + sink.message));
  staged.commit();
  return true;
}

}  // namespace framefield
