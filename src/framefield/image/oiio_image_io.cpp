// Image files through OpenImageIO (part of the OpenImageIO plugin, see oiio_codec.h).

#include "framefield/image/oiio_codec.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>
#include <type_traits>

#include "framefield/core/error.h"

namespace framefield {
namespace {

namespace fs = std::filesystem;

OIIO::TypeDesc type_desc(PixelType t) {
  switch (t) {
    case PixelType::u8:
      return OIIO::TypeDesc::UINT8;
    case PixelType::u16:
      return OIIO::TypeDesc::UINT16;
    case PixelType::f32:
      return OIIO::TypeDesc::FLOAT;
  }
  return OIIO::TypeDesc::UINT8;
}

/// Float copy of an integer image, normalised to [0, 1].
Image to_float(const Image& image) {
  Image out(image.width, image.height, image.channels, PixelType::f32);
  const std::size_t n = image.pixel_count() * image.channels;
  float* o = out.pixels<float>();
  if (image.type == PixelType::u8) {
    for (std::size_t k = 0; k < n; ++k) o[k] = image.pixels<std::uint8_t>()[k] / 255.0f;
  } else {
    for (std::size_t k = 0; k < n; ++k) o[k] = image.pixels<std::uint16_t>()[k] / 65535.0f;
  }
  return out;
}

/// Colour composited over black (alpha dropped), same type: for formats without alpha.
Image composite_over_black(const Image& image) {
  const int K = image.channels - 1;
  Image out(image.width, image.height, K, image.type);
  const std::size_t n = image.pixel_count();
  auto run = [&](auto tag) {
    using T = decltype(tag);
    const T* in = image.pixels<T>();
    T* o = out.pixels<T>();
    for (std::size_t p = 0; p < n; ++p, in += image.channels, o += K) {
      if constexpr (std::is_same_v<T, float>) {
        for (int c = 0; c < K; ++c) o[c] = in[c] * in[K];
      } else {
        constexpr std::uint32_t max = std::numeric_limits<T>::max();
        for (int c = 0; c < K; ++c) {
          o[c] = static_cast<T>((std::uint32_t(in[c]) * in[K] + max / 2) / max);
        }
      }
    }
  };
  visit_pixel_type(image.type, run);
  return out;
}

/// Straight colour from premultiplied colour, in place (alpha 0 keeps colour 0).
void unpremultiply(Image& image) {
  const int C = image.channels, K = C - 1;
  const std::size_t n = image.pixel_count();
  auto run = [&](auto tag) {
    using T = decltype(tag);
    T* p = image.pixels<T>();
    for (std::size_t q = 0; q < n; ++q, p += C) {
      if constexpr (std::is_same_v<T, float>) {
        if (p[K] > 0.0f) {
          for (int c = 0; c < K; ++c) p[c] /= p[K];
        }
      } else {
        constexpr std::uint32_t max = std::numeric_limits<T>::max();
        if (p[K] > 0) {
          for (int c = 0; c < K; ++c) {
            const std::uint32_t v = (std::uint32_t(p[c]) * max + p[K] / 2) / p[K];
            p[c] = static_cast<T>(std::min(v, max));
          }
        }
      }
    }
  };
  visit_pixel_type(image.type, run);
}

/// Premultiplied copy of a float image with alpha (for OpenEXR, whose convention it is).
Image premultiplied(const Image& image) {
  Image out = image;
  const int C = image.channels, K = C - 1;
  float* p = out.pixels<float>();
  for (std::size_t q = 0; q < out.pixel_count(); ++q, p += C) {
    for (int c = 0; c < K; ++c) p[c] *= p[K];
  }
  return out;
}

}  // namespace

std::string oiio_temporary_sibling(const std::string& path) {
  const fs::path target(path);
  static std::atomic<unsigned> counter{0};
  const auto tick = std::chrono::steady_clock::now().time_since_epoch().count();
  const std::string unique = std::to_string(tick) + "-" + std::to_string(counter.fetch_add(1));
  fs::path dir = target.parent_path();
  const std::string name =
      "." + target.stem().string() + ".tmp-" + unique + target.extension().string();
  return (dir.empty() ? fs::path(name) : dir / name).string();
}

Image oiio_read_image(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError("read_image: '" + path + "' does not exist");
  // Ask for alpha as stored (PNG, unassociated TIFF): no premultiplication round trip.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    throw IoError("read_image: cannot read '" + path + "': " + OIIO::geterror());
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1) {
    throw IoError("read_image: '" + path + "' is not a 2D image (" + std::to_string(spec.width) +
                  " x " + std::to_string(spec.height) + " x " + std::to_string(spec.depth) + ")");
  }
  if (spec.nchannels < 1) throw IoError("read_image: '" + path + "' has no channels");
  const int channels = std::min(spec.nchannels, 4);
  PixelType type = PixelType::f32;
  switch (spec.format.basetype) {
    case OIIO::TypeDesc::UINT8:
    case OIIO::TypeDesc::INT8:
      type = PixelType::u8;
      break;
    case OIIO::TypeDesc::UINT16:
    case OIIO::TypeDesc::INT16:
      type = PixelType::u16;
      break;
    default:
      type = PixelType::f32;
      break;
  }
  Image image(spec.width, spec.height, channels, type);
  if (!in->read_image(0, 0, 0, channels, type_desc(type), image.data.data())) {
    throw IoError("read_image: cannot decode '" + path + "': " + in->geterror());
  }
  // Files with associated alpha (OpenEXR, associated TIFF) hold premultiplied colour.
  const bool associated = spec.alpha_channel >= 0 &&
                          spec.get_int_attribute("oiio:UnassociatedAlpha", 0) == 0 &&
                          image.has_alpha() && spec.alpha_channel == image.channels - 1;
  in->close();
  if (associated) unpremultiply(image);
  return image;
}

void oiio_write_image(const std::string& path, const Image& image) {
  const fs::path target(path);
  if (target.extension().empty()) {
    throw IoError("write_image: '" + path + "' has no extension to choose a format");
  }
  auto out = OIIO::ImageOutput::create(path);
  if (!out) {
    throw IoError("write_image: no writer for '" + path + "': " + OIIO::geterror());
  }
  const std::string format = out->format_name();

  const Image* pixels = &image;
  Image flattened;
  if (image.has_alpha() && !out->supports("alpha")) {
    flattened = composite_over_black(image);
    pixels = &flattened;
  }
  OIIO::TypeDesc file_type = type_desc(image.type);
  if (format == "png" && image.type == PixelType::f32) file_type = OIIO::TypeDesc::UINT16;
  if (format == "openexr" && image.type != PixelType::f32) file_type = OIIO::TypeDesc::FLOAT;
  Image converted;
  if (format == "openexr" && pixels->has_alpha()) {  // OpenEXR stores premultiplied colour
    converted = premultiplied(pixels->type == PixelType::f32 ? *pixels : to_float(*pixels));
    pixels = &converted;
  }
  // libjpeg exits the process on images it cannot hold: refuse them here.
  if (format == "jpeg" && (pixels->width > 65500 || pixels->height > 65500)) {
    throw IoError("write_image: '" + path + "': JPEG holds at most 65500 pixels on a side, the " +
                  "image is " + std::to_string(pixels->width) + " x " +
                  std::to_string(pixels->height));
  }

  OIIO::ImageSpec spec(static_cast<int>(pixels->width), static_cast<int>(pixels->height),
                       pixels->channels, file_type);
  if (pixels->width != spec.width || pixels->height != spec.height) {
    throw IoError("write_image: '" + path + "': " + std::to_string(pixels->width) + " x " +
                  std::to_string(pixels->height) + " is too large for the format");
  }
  switch (pixels->channels) {
    case 1:
      spec.channelnames = {"Y"};
      break;
    case 2:
      spec.channelnames = {"Y", "A"};
      break;
    case 3:
      spec.channelnames = {"R", "G", "B"};
      break;
    default:
      spec.channelnames = {"R", "G", "B", "A"};
      break;
  }
  spec.alpha_channel = pixels->has_alpha() ? pixels->channels - 1 : -1;
  if (pixels->has_alpha() && format != "openexr") {
    spec.attribute("oiio:UnassociatedAlpha", 1);  // our colour is straight: write it as is
  }
  if (format == "openexr") spec.attribute("compression", "zip");
  if (format == "png") {
    // zlib level 6 with libpng's adaptive filters takes seconds on a 4k image; level 1 with the
    // "sub" and "up" filters is about 8x faster here and the file grows by about a third.
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", 0x10 | 0x20);  // PNG_FILTER_SUB | PNG_FILTER_UP
  }

  const fs::path tmp = fs::path(oiio_temporary_sibling(target.string()));
  auto fail = [&](const std::string& why) {
    out.reset();
    std::error_code ec;
    fs::remove(tmp, ec);
    throw IoError("write_image: cannot write '" + path + "': " + why);
  };
  if (!out->open(tmp.string(), spec)) fail(out->geterror());
  if (!out->write_image(type_desc(pixels->type), pixels->data.data())) fail(out->geterror());
  if (!out->close()) fail(out->geterror());
  out.reset();
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) fail(ec.message());
}

}  // namespace framefield
