#include "framefield/imageio/pixel_ops.h"

#include <cstring>
#include <limits>
#include <type_traits>
#include <string>
#include <utility>

namespace framefield::detail {

Image oriented(Image image, int orientation) {
  if (orientation < 2 || orientation > 8) return image;
  const std::int64_t W = image.width, H = image.height;
  const bool swap = orientation >= 5;
  Image out(swap ? H : W, swap ? W : H, image.channels, image.type);
  out.icc_profile = std::move(image.icc_profile);
  // The stored pixel shown at (u, v) is (x0 + xu u + xv v, y0 + yu u + yv v).
  struct Map {
    std::int64_t x0, xu, xv, y0, yu, yv;
  };
  const Map maps[9] = {{},
                       {0, 1, 0, 0, 0, 1},
                       {W - 1, -1, 0, 0, 0, 1},
                       {W - 1, -1, 0, H - 1, 0, -1},
                       {0, 1, 0, H - 1, 0, -1},
                       {0, 0, 1, 0, 1, 0},
                       {0, 0, 1, H - 1, -1, 0},
                       {W - 1, 0, -1, H - 1, -1, 0},
                       {W - 1, 0, -1, 0, 1, 0}};
  const Map& m = maps[orientation];
  const std::size_t px = static_cast<std::size_t>(image.channels) * bytes_per_channel(image.type);
  const std::int64_t step = m.yu * W + m.xu;  // stored pixels per step along u
  const std::uint8_t* in = image.data.data();
  std::uint8_t* dst = out.data.data();
  for (std::int64_t v = 0; v < out.height; ++v) {
    std::int64_t at = (m.y0 + m.yv * v) * W + m.x0 + m.xv * v;
    for (std::int64_t u = 0; u < out.width; ++u, at += step, dst += px) {
      std::memcpy(dst, in + static_cast<std::size_t>(at) * px, px);
    }
  }
  return out;
}

bool profile_fits(const std::vector<std::uint8_t>& icc, int channels) {
  if (icc.size() < 132) return false;
  const std::string space(icc.begin() + 16, icc.begin() + 20);
  return channels <= 2 ? space == "GRAY" : space == "RGB ";
}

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

}  // namespace framefield::detail
