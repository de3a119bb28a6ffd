#include "framefield/image/pnm_io.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <memory>
#include <vector>

#include "framefield/core/error.h"

namespace framefield {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

/// Next header integer, skipping whitespace and '#' comments; -1 if there is none.
long read_header_number(std::FILE* f) {
  int c = std::fgetc(f);
  for (;;) {
    while (c != EOF && std::isspace(c)) c = std::fgetc(f);
    if (c != '#') break;
    while (c != EOF && c != '\n') c = std::fgetc(f);
  }
  if (c == EOF || !std::isdigit(c)) return -1;
  long v = 0;
  while (c != EOF && std::isdigit(c)) {
    v = 10 * v + (c - '0');
    if (v > (1L << 40)) return -1;
    c = std::fgetc(f);
  }
  // Exactly one whitespace character ends the number (the last one precedes the data).
  if (c == EOF || !std::isspace(c)) return -1;
  return v;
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

std::optional<Image> read_pnm(const std::string& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw IoError("read_image: cannot open '" + path + "'");
  char magic[2] = {0, 0};
  if (std::fread(magic, 1, 2, f.get()) != 2 || magic[0] != 'P') return std::nullopt;
  if (magic[1] != '5' && magic[1] != '6') return std::nullopt;
  const long w = read_header_number(f.get());
  const long h = read_header_number(f.get());
  const long maxval = read_header_number(f.get());
  if (w <= 0 || h <= 0 || maxval <= 0)
    throw IoError("read_image: '" + path + "': malformed PNM header");
  if (maxval != 255 && maxval != 65535) return std::nullopt;
  const int channels = magic[1] == '5' ? 1 : 3;
  const PixelType type = maxval == 255 ? PixelType::u8 : PixelType::u16;
  Image image(w, h, channels, type);
  const std::size_t bytes = image.data.size();
  if (std::fread(image.data.data(), 1, bytes, f.get()) != bytes)
    throw IoError("read_image: '" + path + "': truncated (expected " + std::to_string(bytes) +
                  " bytes of pixel data for " + std::to_string(w) + " x " + std::to_string(h) +
                  ")");
  if (type == PixelType::u16) swap_bytes_16(image.data.data(), bytes / 2);
  return image;
}

bool write_pnm(const std::string& path, const Image& image) {
  if (image.type == PixelType::f32) return false;
  const std::string tmp = path + ".part";
  const int colour = image.channels >= 3 ? 3 : 1;
  const int bpc = bytes_per_channel(image.type);
  const std::uint32_t max = image.type == PixelType::u8 ? 255u : 65535u;
  File f(std::fopen(tmp.c_str(), "wb"));
  if (!f) throw IoError("write_image: cannot open '" + path + "' for writing");
  auto fail = [&]() {
    f.reset();
    std::remove(tmp.c_str());
    throw IoError("write_image: cannot write '" + path + "'");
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
  if (std::fclose(f.release()) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw IoError("write_image: cannot write '" + path + "'");
  }
  return true;
}

}  // namespace framefield
