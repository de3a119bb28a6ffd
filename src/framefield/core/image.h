#pragma once
/// \file image.h
/// Plain interleaved image data shared by the image, render and viewer modules.
/// Reading and writing files lives in the imageio module (imageio/image_io.h).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace framefield {

/// Storage type of one channel.
enum class PixelType { u8, u16, f32 };

/// Bytes per channel of a pixel type.
inline int bytes_per_channel(PixelType t) { return t == PixelType::u8 ? 1 : t == PixelType::u16 ? 2 : 4; }

/// Calls `f(T{})` with T the channel type of `type` (std::uint8_t, std::uint16_t or
/// float), so that one generic lambda serves every pixel type.
template <class F>
decltype(auto) visit_pixel_type(PixelType type, F&& f) {
  switch (type) {
    case PixelType::u8:
      return f(std::uint8_t{});
    case PixelType::u16:
      return f(std::uint16_t{});
    default:
      return f(float{});
  }
}

/// Bytes of a width x height image with `channels` channels of type `type`, or nothing if
/// a size is negative or the product overflows (core/storage.h, checked_product).
std::optional<std::size_t> image_bytes(std::int64_t width, std::int64_t height, int channels,
                                       PixelType type);

/// An interleaved image: pixel (x, y) channel c is at ((y * width + x) * channels + c).
/// x runs right, y runs down, pixel centres are at integer + 0.5 (docs/conventions.md).
/// 1 channel = grey, 2 = grey + alpha, 3 = RGB, 4 = RGBA. Integer types are
/// normalised to [0, 1] by their maximum value when interpreted as colour.
///
/// Colour encoding: integer pixels are display-encoded (the sRGB transfer curve, or
/// whatever `icc_profile` says), float pixels are linear light; image/image_io.h converts
/// between the two where a file's type differs from the image's (an 8-bit image written to
/// OpenEXR is linearised).
struct Image {
  std::int64_t width = 0;
  std::int64_t height = 0;
  int channels = 0;
  PixelType type = PixelType::u8;
  std::vector<std::uint8_t> data;  ///< width * height * channels * bytes_per_channel(type) bytes
  /// The ICC colour profile of the file the pixels came from (empty: none, sRGB assumed).
  /// Carried, not applied: writers that can hold one embed it when its colour space
  /// (grey or RGB) matches the channels.
  std::vector<std::uint8_t> icc_profile;

  Image() = default;
  /// A zero-filled image; large ones are backed by huge pages (core/storage.h).
  /// \throw InvalidInput if a size is negative or the byte size overflows.
  Image(std::int64_t w, std::int64_t h, int c, PixelType t);

  bool empty() const { return width == 0 || height == 0; }
  bool has_alpha() const { return channels == 2 || channels == 4; }
  std::size_t pixel_count() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }

  template <class T>
  T* pixels() { return reinterpret_cast<T*>(data.data()); }
  template <class T>
  const T* pixels() const { return reinterpret_cast<const T*>(data.data()); }
};

}  // namespace framefield
