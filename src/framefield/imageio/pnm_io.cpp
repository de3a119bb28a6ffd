#include "framefield/imageio/pnm_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"

namespace framefield {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

/// Next header number, skipping whitespace and '#' comments. `field` names it in messages.
std::int64_t header_number(std::FILE* f, const std::string& path, const char* field) {
  const auto malformed = [&](const std::string& why) {
    return IoError("'" + path + "': malformed PNM header: " + why);
  };
  int c = std::fgetc(f);
  for (;;) {
    while (c != EOF && std::isspace(c)) c = std::fgetc(f);
    if (c != '#') break;
    while (c != EOF && c != '\n') c = std::fgetc(f);
  }
  if (c == EOF) throw malformed(std::string("the file ends before the ") + field);
  if (!std::isdigit(c)) throw malformed(std::string("the ") + field + " is not a number");
  std::int64_t v = 0;
  while (c != EOF && std::isdigit(c)) {
    if (v > (std::numeric_limits<std::int64_t>::max() - 9) / 10)
      throw malformed(std::string("the ") + field + " has too many digits");
    v = 10 * v + (c - '0');
    c = std::fgetc(f);
  }
  // Exactly one whitespace character ends the number (the last one precedes the data).
  if (c == EOF || !std::isspace(c))
    throw malformed(std::string("the ") + field + " is not followed by whitespace");
  return v;
}

/// Bytes left in `f` after the current position, or -1 if it is not a regular file.
std::int64_t bytes_left(std::FILE* f) {
  struct stat st {};
  if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) return -1;
  const long pos = std::ftell(f);
  return pos < 0 ? -1 : std::max<std::int64_t>(0, st.st_size - pos);
}

/// Samples stored with a maxval other than 255 / 65535, scaled in place to the type's range.
/// \throw IoError naming the first sample above maxval.
template <class T>
void rescale(Image& image, std::uint32_t maxval, const std::string& path) {
  constexpr std::uint32_t full = std::numeric_limits<T>::max();
  T* p = image.pixels<T>();
  const std::size_t n = image.data.size() / sizeof(T);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t v = p[k];
    if (v > maxval) {
      const std::size_t pixel = k / static_cast<std::size_t>(image.channels);
      throw IoError("'" + path + "': sample " + std::to_string(v) + " at pixel (" +
                    std::to_string(pixel % static_cast<std::size_t>(image.width)) + ", " +
                    std::to_string(pixel / static_cast<std::size_t>(image.width)) +
                    ") is above the maxval " + std::to_string(maxval));
    }
    p[k] = static_cast<T>((v * full + maxval / 2) / maxval);
  }
}

/// PNM stores 16-bit samples big-endian.
void swap_bytes_16(std::uint8_t* p, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) std::swap(p[2 * i], p[2 * i + 1]);
}

}  // namespace

bool is_pnm_path(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return false;
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "ppm" || ext == "pgm" || ext == "pnm";
}

std::optional<Image> read_pnm(const std::string& path, const ImageReadOptions& options) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw IoError("'" + path + "': cannot open (" + std::strerror(errno) + ")");
  char magic[2] = {0, 0};
  if (std::fread(magic, 1, 2, f.get()) != 2 || magic[0] != 'P') return std::nullopt;
  if (magic[1] != '5' && magic[1] != '6') return std::nullopt;
  const std::int64_t w = header_number(f.get(), path, "width");
  const std::int64_t h = header_number(f.get(), path, "height");
  const std::int64_t maxval = header_number(f.get(), path, "maxval");
  if (w <= 0 || h <= 0) {
    throw IoError("'" + path + "': malformed PNM header: the size is " + std::to_string(w) + " x " +
                  std::to_string(h));
  }
  if (maxval < 1 || maxval > 65535) {
    throw IoError("'" + path + "': malformed PNM header: maxval " + std::to_string(maxval) +
                  " is out of range (1 to 65535: PNM holds at most 16 bits per sample)");
  }
  check_pixel_limit(path, w, h, options);
  const int channels = magic[1] == '5' ? 1 : 3;
  const PixelType type = maxval < 256 ? PixelType::u8 : PixelType::u16;
  const std::optional<std::size_t> bytes = image_bytes(w, h, channels, type);
  if (!bytes)
    throw IoError("'" + path + "': " + std::to_string(w) + " x " + std::to_string(h) +
                  " is too large (the size overflows)");
  // Compare the header's claim with the file before allocating: a tiny file must not make
  // us zero-fill gigabytes before finding out it is truncated.
  const std::int64_t left = bytes_left(f.get());
  const auto truncated = [&](std::int64_t holds) {
    return IoError("'" + path + "': truncated: the header says " + std::to_string(w) + " x " +
                   std::to_string(h) + " (" + std::to_string(*bytes) +
                   " bytes of pixel data), the file holds " + std::to_string(holds));
  };
  if (left >= 0 && static_cast<std::uint64_t>(left) < *bytes) throw truncated(left);
  Image image(w, h, channels, type);
  const std::size_t got = std::fread(image.data.data(), 1, *bytes, f.get());
  if (got != *bytes) throw truncated(static_cast<std::int64_t>(got));
  if (type == PixelType::u16) swap_bytes_16(image.data.data(), *bytes / 2);
  if (maxval != 255 && maxval != 65535) {
    if (type == PixelType::u8) {
      rescale<std::uint8_t>(image, static_cast<std::uint32_t>(maxval), path);
    } else {
      rescale<std::uint16_t>(image, static_cast<std::uint32_t>(maxval), path);
    }
  }
  return image;
}

bool write_pnm(const std::string& path, const Image& image) {
  if (image.type == PixelType::f32) return false;
  StagedFile staged(path);
  const int colour = image.channels >= 3 ? 3 : 1;
  const int bpc = bytes_per_channel(image.type);
  const std::uint32_t max = image.type == PixelType::u8 ? 255u : 65535u;
  File f(std::fopen(staged.path().c_str(), "wb"));
  if (!f) throw IoError("cannot write '" + path + "': " + std::strerror(errno));
  auto fail = [&]() {
    const int err = errno;
    f.reset();  // ~StagedFile removes the temporary file
    throw IoError("cannot write '" + path + "': " + std::strerror(err));
  };
  const std::string header = std::string(colour == 3 ? "P6" : "P5") + "\n" +
                             std::to_string(image.width) + " " + std::to_string(image.height) +
                             "\n" + std::to_string(max) + "\n";
  if (std::fwrite(header.data(), 1, header.size(), f.get()) != header.size()) fail();

  const std::size_t row_samples = static_cast<std::size_t>(image.width) * colour;
  const bool direct = !image.has_alpha() && bpc == 1;
  if (direct) {
    if (std::fwrite(image.data.data(), 1, image.data.size(), f.get()) != image.data.size()) fail();
  } else {
    // Row by row: drop alpha by compositing over black, and write 16-bit big-endian.
    std::vector<std::uint8_t> row(row_samples * bpc);
    for (std::int64_t y = 0; y < image.height; ++y) {
      for (std::int64_t x = 0; x < image.width; ++x) {
        const std::size_t src = (static_cast<std::size_t>(y) * image.width + x) * image.channels;
        for (int c = 0; c < colour; ++c) {
          std::uint32_t v, a = max;
          if (bpc == 1) {
            v = image.pixels<std::uint8_t>()[src + c];
            if (image.has_alpha()) a = image.pixels<std::uint8_t>()[src + image.channels - 1];
          } else {
            v = image.pixels<std::uint16_t>()[src + c];
            if (image.has_alpha()) a = image.pixels<std::uint16_t>()[src + image.channels - 1];
          }
          v = (v * a + max / 2) / max;
          const std::size_t dst = static_cast<std::size_t>(x) * colour + c;
          if (bpc == 1) {
            row[dst] = static_cast<std::uint8_t>(v);
          } else {
            row[2 * dst] = static_cast<std::uint8_t>(v >> 8);
            row[2 * dst + 1] = static_cast<std::uint8_t>(v & 0xff);
          }
        }
      }
      if (std::fwrite(row.data(), 1, row.size(), f.get()) != row.size()) fail();
    }
  }
  if (std::fclose(f.release()) != 0)
    throw IoError("cannot write '" + path + "': " + std::strerror(errno));
  staged.commit();
  return true;
}

}  // namespace framefield
