// Image files through OpenImageIO (part of the OpenImageIO plugin, see oiio_codec.h).

#include "framefield/imageio/oiio_codec.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>
#include <type_traits>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/imageio/pixel_ops.h"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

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

/// The sRGB transfer curve (IEC 61966-2-1): display-encoded value -> linear light, and back.
float srgb_to_linear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}
float linear_to_srgb(float v) {
  if (!(v > 0.0f)) return 0.0f;  // also NaN
  if (v >= 1.0f) return 1.0f;
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

/// Float copy of an integer image in linear light: colour through the sRGB curve, alpha
/// (the last channel of 2 or 4) only normalised to [0, 1]. For files whose values are linear
/// (OpenEXR); a lookup table per integer value.
Image linearised(const Image& image) {
  Image out(image.width, image.height, image.channels, PixelType::f32);
  const int C = image.channels;
  const bool alpha = image.has_alpha();
  auto run = [&](auto tag) {
    using T = decltype(tag);
    if constexpr (!std::is_same_v<T, float>) {
      constexpr std::uint32_t max = std::numeric_limits<T>::max();
      std::vector<float> colour(max + 1), straight(max + 1);
      for (std::uint32_t v = 0; v <= max; ++v) {
        straight[v] = static_cast<float>(v) / static_cast<float>(max);
        colour[v] = srgb_to_linear(straight[v]);
      }
      const T* in = image.pixels<T>();
      float* o = out.pixels<float>();
      const std::size_t n = image.pixel_count() * static_cast<std::size_t>(C);
      for (std::size_t k = 0; k < n; ++k) {
        const bool is_alpha = alpha && static_cast<int>(k % C) == C - 1;
        o[k] = is_alpha ? straight[in[k]] : colour[in[k]];
      }
    }
  };
  visit_pixel_type(image.type, run);
  return out;
}

/// Copy of a linear float image with colour encoded by the sRGB curve (clamped to [0, 1];
/// alpha only clamped): for files that store display-encoded integers (PNG, JPEG, ...).
Image srgb_encoded(const Image& image) {
  Image out = image;
  const int C = image.channels;
  const bool alpha = image.has_alpha();
  float* p = out.pixels<float>();
  const std::size_t n = out.pixel_count() * static_cast<std::size_t>(C);
  for (std::size_t k = 0; k < n; ++k) {
    const bool is_alpha = alpha && static_cast<int>(k % C) == C - 1;
    p[k] = is_alpha ? std::clamp(p[k], 0.0f, 1.0f) : linear_to_srgb(p[k]);
    if (std::isnan(p[k])) p[k] = 0.0f;
  }
  return out;
}

/// OpenImageIO's messages, on one line.
std::string one_line(std::string message) {
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  for (char& c : message)
    if (c == '\n') c = ';';
  return message;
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

Image oiio_read_image(const std::string& path, const ImageReadOptions& options) {
  // Ask for alpha as stored (PNG, unassociated TIFF): no premultiplication round trip.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw IoError("cannot read '" + path + "': " + one_line(OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1) {
    throw IoError("'" + path + "' is not a 2D image (" + std::to_string(spec.width) + " x " +
                  std::to_string(spec.height) + " x " + std::to_string(spec.depth) + ")");
  }
  if (spec.nchannels < 1) throw IoError("'" + path + "' has no channels");
  check_pixel_limit(path, spec.width, spec.height, options);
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
#if defined(__SANITIZE_ADDRESS__)
  // OpenImageIO 2.4's PNG reader leaks a string when libpng jumps out of a damaged file;
  // that leak is not ours, so the sanitizer build does not count what the decoder allocates.
  __lsan_disable();
#endif
  const bool decoded = in->read_image(0, 0, 0, channels, type_desc(type), image.data.data());
#if defined(__SANITIZE_ADDRESS__)
  __lsan_enable();
#endif
  // Some decoders report damage only as an error message after a "successful" read: libjpeg
  // fills the missing part of a truncated JPEG with grey and says "Premature end of JPEG file".
  const std::string damage = in->geterror();
  if (!decoded || !damage.empty()) {
    throw IoError("'" + path + "' is damaged or truncated: " +
                  one_line(damage.empty() ? std::string("the decoder failed") : damage));
  }
  if (const OIIO::ParamValue* icc = spec.find_attribute("ICCProfile");
      icc && icc->type().basetype == OIIO::TypeDesc::UINT8 && icc->datasize() > 0) {
    const auto* bytes = static_cast<const std::uint8_t*>(icc->data());
    image.icc_profile.assign(bytes, bytes + icc->datasize());
  }
  const int orientation = spec.get_int_attribute("Orientation", 1);
  // Files with associated alpha (OpenEXR, associated TIFF) hold premultiplied colour.
  const bool associated = spec.alpha_channel >= 0 &&
                          spec.get_int_attribute("oiio:UnassociatedAlpha", 0) == 0 &&
                          image.has_alpha() && spec.alpha_channel == image.channels - 1;
  in->close();
  if (associated) unpremultiply(image);
  return detail::oriented(std::move(image), orientation);
}

void oiio_check_image_format(const std::string& path) {
  if (fs::path(path).extension().empty())
    throw IoError("'" + path + "' has no extension to choose an image format by (e.g. .png)");
  auto out = OIIO::ImageOutput::create(path);
  if (!out) {
    throw IoError("'" + path + "': no image format for the extension " +
                  fs::path(path).extension().string() + " (" + one_line(OIIO::geterror()) + ")");
  }
}

void oiio_write_image(const std::string& path, const Image& image) {
  oiio_check_image_format(path);
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw IoError("cannot write '" + path + "': " + one_line(OIIO::geterror()));
  const std::string format = out->format_name();

  const Image* pixels = &image;
  Image flattened;
  if (image.has_alpha() && !out->supports("alpha")) {
    flattened = detail::composite_over_black(image);
    pixels = &flattened;
  }
  OIIO::TypeDesc file_type = type_desc(image.type);
  if (format == "png" && image.type == PixelType::f32) file_type = OIIO::TypeDesc::UINT16;
  if (format == "openexr" && image.type != PixelType::f32) file_type = OIIO::TypeDesc::FLOAT;
  // libjpeg exits the process on images it cannot hold: refuse them here.
  if (format == "jpeg" && (pixels->width > 65500 || pixels->height > 65500)) {
    throw IoError("cannot write '" + path + "': JPEG holds at most 65500 pixels on a side, the " +
                  "image is " + std::to_string(pixels->width) + " x " +
                  std::to_string(pixels->height));
  }

  OIIO::ImageSpec spec(static_cast<int>(pixels->width), static_cast<int>(pixels->height),
                       pixels->channels, file_type);
  if (pixels->width != spec.width || pixels->height != spec.height) {
    throw IoError("cannot write '" + path + "': " + std::to_string(pixels->width) + " x " +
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
  // The source's colour profile travels with the pixels (PNG iCCP, JPEG APP2, TIFF tag). Not
  // into OpenEXR, whose values are linear: a profile of display-encoded data would lie there.
  if (format != "openexr" && detail::profile_fits(image.icc_profile, pixels->channels)) {
    spec.attribute(
        "ICCProfile",
        OIIO::TypeDesc(OIIO::TypeDesc::UINT8, static_cast<int>(image.icc_profile.size())),
        image.icc_profile.data());
  }
  if (format == "openexr") spec.attribute("compression", "zip");
  if (format == "png") {
    // zlib level 6 with libpng's adaptive filters takes seconds on a 4k image; level 1 with the
    // "sub" and "up" filters is about 8x faster here and the file grows by about a third.
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", 0x10 | 0x20);  // PNG_FILTER_SUB | PNG_FILTER_UP
  }

  StagedFile staged(path);
  auto fail = [&](const std::string& why) {
    out.reset();  // closes the temporary file; ~StagedFile removes it
    throw IoError("cannot write '" + path + "': " + one_line(why));
  };
  if (!out->open(staged.path(), spec)) fail(out->geterror());
  // Integer pixels are display-encoded, float pixels linear (core/image.h): convert where the
  // file's type (as the writer settled it) differs.
  const bool file_float = out->spec().format.is_floating_point();
  Image converted;
  if (pixels->type == PixelType::f32 && !file_float) {
    converted = srgb_encoded(*pixels);
    pixels = &converted;
  } else if (pixels->type != PixelType::f32 && file_float) {
    converted = linearised(*pixels);
    pixels = &converted;
  }
  if (format == "openexr" && pixels->has_alpha()) {  // OpenEXR stores premultiplied colour
    converted = premultiplied(*pixels);
    pixels = &converted;
  }
  if (!out->write_image(type_desc(pixels->type), pixels->data.data())) fail(out->geterror());
  if (!out->close()) fail(out->geterror());
  out.reset();
  staged.commit();
}

}  // namespace framefield
