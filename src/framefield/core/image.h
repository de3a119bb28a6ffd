#pragma once
/// \file image.h
/// Plain interleaved image data shared by the image, render and viewer modules.
/// Reading and writing files lives in the image module (image/image_io.h).

#include <cstddef>
#include <cstdint>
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

/// An interleaved image: pixel (x, y) channel c is at ((y * width + x) * channels + c).
/// x runs right, y runs down, pixel centres are at integer + 0.5 (docs/conventions.md).
/// 1 channel = grey, 2 = grey + alpha, 3 = RGB, 4 = RGBA. Integer types are
/// normalised to [0, 1] by their maximum value when interpreted as colour.
struct Image {
  std::int64_t width = 0;
  std::int64_t height = 0;
  int channels = 0;
  PixelType type = PixelType::u8;
  std::vector<std::uint8_t> data;  ///< width * height * channels * bytes_per_channel(type) bytes

  Image() = default;
  /// A zero-filled image; large ones are backed by huge pages (core/storage.h).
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
