#include "framefield/imageio/jpeg_io.h"

#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

// jpeglib.h needs FILE and size_t declared first.
#include <jerror.h>
#include <jpeglib.h>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/imageio/pixel_ops.h"

namespace framefield {
namespace {

/// libjpeg's error manager, with errors turned into a longjmp and warnings remembered (a
/// truncated file decodes "successfully" with a grey lower part and a warning).
struct ErrorManager {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  std::string message;
  bool warned = false;
};

std::string message_of(j_common_ptr info) {
  char text[JMSG_LENGTH_MAX] = {};
  (*info->err->format_message)(info, text);
  return text;
}

[[noreturn]] void on_error(j_common_ptr info) {
  auto* err = reinterpret_cast<ErrorManager*>(info->err);
  err->message = message_of(info);
  std::longjmp(err->jump, 1);
}

void on_message(j_common_ptr info, int level) {
  auto* err = reinterpret_cast<ErrorManager*>(info->err);
  if (level < 0 && !err->warned) {  // a warning: corrupt or missing data
    err->warned = true;
    err->message = message_of(info);
  }
}

struct File {
  FILE* f = nullptr;
  ~File() {
    if (f) std::fclose(f);
  }
};

/// The orientation tag (0x0112) of an EXIF block ("Exif\0\0" + TIFF), 1 if absent or unreadable.
int exif_orientation(const std::uint8_t* data, std::size_t size) {
  if (size < 14 || std::memcmp(data, "Exif\0\0", 6) != 0) return 1;
  const std::uint8_t* tiff = data + 6;
  const std::size_t n = size - 6;
  const bool little = tiff[0] == 'I' && tiff[1] == 'I';
  if (!little && !(tiff[0] == 'M' && tiff[1] == 'M')) return 1;
  auto u16 = [&](std::size_t at) -> unsigned {
    return little ? tiff[at] | (tiff[at + 1] << 8) : (tiff[at] << 8) | tiff[at + 1];
  };
  auto u32 = [&](std::size_t at) -> std::uint32_t {
    return little ? std::uint32_t(u16(at)) | (std::uint32_t(u16(at + 2)) << 16)
                  : (std::uint32_t(u16(at)) << 16) | u16(at + 2);
  };
  const std::uint32_t ifd = u32(4);
  if (ifd > n || n - ifd < 2) return 1;
  const unsigned entries = u16(ifd);
  for (unsigned i = 0; i < entries; ++i) {
    const std::size_t at = ifd + 2 + 12 * std::size_t{i};
    if (at + 12 > n) return 1;
    if (u16(at) == 0x0112 && u16(at + 2) == 3) {  // SHORT
      const unsigned v = u16(at + 8);
      return v >= 1 && v <= 8 ? static_cast<int>(v) : 1;
    }
  }
  return 1;
}

}  // namespace

bool is_jpeg_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".jpg" || ext == ".jpeg" || ext == ".jpe";
}

std::optional<Image> read_jpeg(const std::string& path, const ImageReadOptions& options) {
  File file;
  file.f = std::fopen(path.c_str(), "rb");
  if (!file.f) throw IoError("cannot read '" + path + "': it cannot be opened");
  unsigned char magic[3] = {};
  if (std::fread(magic, 1, 3, file.f) != 3 || magic[0] != 0xFF || magic[1] != 0xD8 ||
      magic[2] != 0xFF)
    throw IoError("cannot read '" + path + "': it is not a JPEG file");
  std::rewind(file.f);

  jpeg_decompress_struct info{};
  ErrorManager err;
  info.err = jpeg_std_error(&err.base);
  err.base.error_exit = on_error;
  err.base.emit_message = on_message;
  // Everything the longjmp target reads is declared before it.
  Image image;
  std::vector<JSAMPROW> rows;
  volatile int orientation = 1;
  enum class Outcome { decoded, declined, too_large, failed };
  volatile Outcome outcome = Outcome::failed;
  volatile std::int64_t width = 0, height = 0;
  if (setjmp(err.jump) == 0) {
    jpeg_create_decompress(&info);
    jpeg_stdio_src(&info, file.f);
    jpeg_save_markers(&info, JPEG_APP0 + 1, 0xFFFF);  // EXIF
    jpeg_save_markers(&info, JPEG_APP0 + 2, 0xFFFF);  // ICC
    jpeg_read_header(&info, TRUE);
    const bool grey = info.jpeg_color_space == JCS_GRAYSCALE;
    const bool colour = info.jpeg_color_space == JCS_YCbCr || info.jpeg_color_space == JCS_RGB;
    if (info.data_precision != 8 || !(grey || colour)) {
      outcome = Outcome::declined;
    } else if (width = info.image_width, height = info.image_height;
               static_cast<double>(width) * static_cast<double>(height) >
               static_cast<double>(options.max_pixels)) {
      outcome = Outcome::too_large;
    } else {
      info.out_color_space = grey ? JCS_GRAYSCALE : JCS_RGB;
      for (jpeg_saved_marker_ptr m = info.marker_list; m; m = m->next)
        if (m->marker == JPEG_APP0 + 1) orientation = exif_orientation(m->data, m->data_length);
      JOCTET* icc = nullptr;
      unsigned int icc_size = 0;
      if (jpeg_read_icc_profile(&info, &icc, &icc_size) && icc) {
        image.icc_profile.assign(icc, icc + icc_size);
        std::free(icc);
      }
      jpeg_start_decompress(&info);
      const std::vector<std::uint8_t> profile = std::move(image.icc_profile);
      image = Image(info.output_width, info.output_height, info.output_components, PixelType::u8);
      image.icc_profile = profile;
      const std::size_t stride = std::size_t{info.output_width} * info.output_components;
      while (info.output_scanline < info.output_height) {
        JSAMPROW row = image.data.data() + info.output_scanline * stride;
        jpeg_read_scanlines(&info, &row, 1);
      }
      jpeg_finish_decompress(&info);
      outcome = Outcome::decoded;
    }
  }
  jpeg_destroy_decompress(&info);
  if (outcome == Outcome::declined) return std::nullopt;
  if (outcome == Outcome::too_large) {
    check_pixel_limit(path, width, height, options);
    throw IoError("'" + path + "' is too large");
  }
  if (outcome == Outcome::failed || err.warned)
    throw IoError("'" + path + "' is damaged or truncated: " + err.message);
  return detail::oriented(std::move(image), orientation);
}

bool write_jpeg(const std::string& path, const Image& image) {
  if (image.empty() || image.channels < 1 || image.channels > 4)
    throw InvalidInput("write_jpeg: cannot write a " + std::to_string(image.width) + " x " +
                       std::to_string(image.height) + " image with " +
                       std::to_string(image.channels) + " channels to '" + path + "'");
  if (image.type != PixelType::u8) return false;
  if (image.width > 65500 || image.height > 65500) {
    throw IoError("cannot write '" + path + "': JPEG holds at most 65500 pixels on a side, the " +
                  "image is " + std::to_string(image.width) + " x " +
                  std::to_string(image.height));
  }
  if (image.data.size() != image.pixel_count() * static_cast<std::size_t>(image.channels))
    throw InvalidInput("write_jpeg: image data size does not match its header ('" + path + "')");
  Image flat;
  const Image* pixels = &image;
  if (image.has_alpha()) {
    flat = detail::composite_over_black(image);
    pixels = &flat;
  }
  const bool icc = detail::profile_fits(image.icc_profile, pixels->channels);

  StagedFile staged(path);
  File file;
  file.f = std::fopen(staged.path().c_str(), "wb");
  if (!file.f)
    throw IoError("cannot write '" + path + "': the folder does not exist or is not writable");
  jpeg_compress_struct info{};
  ErrorManager err;
  info.err = jpeg_std_error(&err.base);
  err.base.error_exit = on_error;
  err.base.emit_message = on_message;
  volatile bool ok = false;
  if (setjmp(err.jump) == 0) {
    jpeg_create_compress(&info);
    jpeg_stdio_dest(&info, file.f);
    info.image_width = static_cast<JDIMENSION>(pixels->width);
    info.image_height = static_cast<JDIMENSION>(pixels->height);
    info.input_components = pixels->channels;
    info.in_color_space = pixels->channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
    jpeg_set_defaults(&info);
    jpeg_set_quality(&info, 98, TRUE);
    jpeg_start_compress(&info, TRUE);
    if (icc) {
      jpeg_write_icc_profile(&info, image.icc_profile.data(),
                             static_cast<unsigned int>(image.icc_profile.size()));
    }
    const std::size_t stride = static_cast<std::size_t>(pixels->width) * pixels->channels;
    while (info.next_scanline < info.image_height) {
      JSAMPROW row = const_cast<JSAMPROW>(pixels->data.data() + info.next_scanline * stride);
      jpeg_write_scanlines(&info, &row, 1);
    }
    jpeg_finish_compress(&info);
    ok = true;
  }
  jpeg_destroy_compress(&info);
  if (ok && std::fflush(file.f) != 0) ok = false;
  if (std::fclose(file.f) != 0) ok = false;
  file.f = nullptr;
  if (!ok)  // ~StagedFile removes the temporary file
    throw IoError("cannot write '" + path + "'" + (err.message.empty() ? "" : ": " + err.message));
  staged.commit();
  return true;
}

}  // namespace framefield
