#pragma once
/// \file bilinear_u8.h
/// Internal to warp2d: the integer path for 8-bit opaque images (grey, RGB) with bilinear
/// taps, one tap per pixel or a supersampled footprint, with SSE2 for RGB where available.
/// Positions are fixed point with kFracBits fractional bits (1/128 pixel, four times finer
/// than OpenCV's remap); the four weights are products of 7-bit fractions and sum to 2^14, so a
/// position on a pixel centre copies it. Results agree with shade_pixel<LinearKernel> up to
/// one level (docs/resampling.md, "8-bit paths").

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "framefield/warp2d/detail/filter_kernels.h"

namespace framefield {
namespace detail {

constexpr int kFracBits = 7;
constexpr std::uint32_t kFrac = 1u << kFracBits;
constexpr int kWeightBits = 2 * kFracBits;

#if defined(__SSE2__)
/// Bilinear sums (value * 2^14) of an RGB pixel quad as 32-bit lanes R, G, B, (junk). The 4-byte
/// loads read one byte past each pixel, so p11 must not be the last pixel of the image.
inline __m128i bilinear_rgb_sse2(const std::uint8_t* p00, const std::uint8_t* p01,
                                 const std::uint8_t* p10, const std::uint8_t* p11,
                                 std::uint32_t w00, std::uint32_t w01, std::uint32_t w10,
                                 std::uint32_t w11) {
  auto load = [](const std::uint8_t* p) {
    std::int32_t q;
    std::memcpy(&q, p, 4);
    return _mm_cvtsi32_si128(q);
  };
  const __m128i zero = _mm_setzero_si128();
  // 16-bit lanes r00 r01 g00 g01 b00 b01 . . (and the same for the lower row).
  const __m128i top = _mm_unpacklo_epi8(_mm_unpacklo_epi8(load(p00), load(p01)), zero);
  const __m128i bot = _mm_unpacklo_epi8(_mm_unpacklo_epi8(load(p10), load(p11)), zero);
  const __m128i wt = _mm_set1_epi32(std::int32_t((w01 << 16) | w00));
  const __m128i wb = _mm_set1_epi32(std::int32_t((w11 << 16) | w10));
  return _mm_add_epi32(_mm_madd_epi16(top, wt), _mm_madd_epi16(bot, wb));
}
#endif

/// Bilinear sum (value * 2^14) per channel at fixed-point X = x - 0.5, Y = y - 0.5.
template <int C>
inline void bilinear_u8_fixed(const Source<std::uint8_t, C>& s, i64 X, i64 Y, std::uint32_t* v) {
  const i64 xi = X >> kFracBits, yi = Y >> kFracBits;  // arithmetic shift: floor
  const std::uint32_t fx = std::uint32_t(X) & (kFrac - 1), fy = std::uint32_t(Y) & (kFrac - 1);
  const std::uint32_t w11 = fx * fy, w10 = (kFrac - fx) * fy, w01 = fx * (kFrac - fy),
                      w00 = (kFrac - fx) * (kFrac - fy);
  const std::uint8_t *p00, *p01, *p10, *p11;
  if (xi >= 0 && yi >= 0 && xi + 1 < s.w && yi + 1 < s.h) {
    p00 = s.px + (yi * s.w + xi) * C;
    p01 = p00 + C;
    p10 = p00 + s.w * C;
    p11 = p10 + C;
#if defined(__SSE2__)
    if constexpr (C == 3) {
      if (yi + 2 < s.h || xi + 2 < s.w) {
        alignas(16) std::uint32_t lanes[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(lanes),
                        bilinear_rgb_sse2(p00, p01, p10, p11, w00, w01, w10, w11));
        v[0] = lanes[0];
        v[1] = lanes[1];
        v[2] = lanes[2];
        return;
      }
    }
#endif
  } else {
    s.clamped_quad(xi, yi, p00, p01, p10, p11);
  }
  for (int c = 0; c < C; ++c) v[c] = p00[c] * w00 + p01[c] * w01 + p10[c] * w10 + p11[c] * w11;
}

/// One bilinear 8-bit opaque output pixel.
template <int C>
inline void bilinear_u8(const Source<std::uint8_t, C>& s, i64 X, i64 Y, std::uint8_t* o) {
#if defined(__SSE2__)
  if constexpr (C == 3) {
    const i64 xi = X >> kFracBits, yi = Y >> kFracBits;
    if (xi >= 0 && yi >= 0 && xi + 1 < s.w && yi + 1 < s.h && (yi + 2 < s.h || xi + 2 < s.w)) {
      const std::uint32_t fx = std::uint32_t(X) & (kFrac - 1), fy = std::uint32_t(Y) & (kFrac - 1);
      const std::uint8_t* p00 = s.px + (yi * s.w + xi) * 3;
      const std::uint8_t* p10 = p00 + s.w * 3;
      __m128i v = bilinear_rgb_sse2(p00, p00 + 3, p10, p10 + 3, (kFrac - fx) * (kFrac - fy),
                                    fx * (kFrac - fy), (kFrac - fx) * fy, fx * fy);
      v = _mm_srli_epi32(_mm_add_epi32(v, _mm_set1_epi32(1 << (kWeightBits - 1))), kWeightBits);
      v = _mm_packus_epi16(_mm_packs_epi32(v, v), v);
      const std::uint32_t rgba = std::uint32_t(_mm_cvtsi128_si32(v)) | 0xff000000u;
      std::memcpy(o, &rgba, 4);  // little-endian: R, G, B, A
      return;
    }
  }
#endif
  std::uint32_t v[C];
  bilinear_u8_fixed<C>(s, X, Y, v);
  constexpr std::uint32_t half = 1u << (kWeightBits - 1);
  for (int c = 0; c < C; ++c) o[c] = static_cast<std::uint8_t>((v[c] + half) >> kWeightBits);
  o[C] = 255;
}

/// Fixed point (kFracBits, rounded) of a sample position minus the half-pixel, or false when it
/// is too far out for the integer path.
inline bool fixed_position(double x, i64& X) {
  if (!(std::abs(x) < 1e12)) return false;
  const double d = (x - 0.5) * double(kFrac) + 0.5;
  X = static_cast<i64>(d);  // truncation, then floor
  X -= double(X) > d;
  return true;
}

/// Most footprint taps of the integer path: every tap adds less than 255 * 2^14 to a 32-bit sum.
constexpr int kMaxFixedTaps = 256;

/// Footprint taps of the integer path: offsets from the sample position in fixed point
/// (kFracBits), as x, y pairs, with their bounding box.
struct FixedTaps {
  const std::int32_t* xy = nullptr;
  int n = 0;
  std::int32_t x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  float scale = 0.0f;  ///< 1 / (n * 2^kWeightBits): sum of the taps -> 8-bit value
};

/// Writes the na x nb taps of the footprint with axes a, b (box-weighted regular grid, as
/// shade_pixel) to `xy` (2 * na * nb values) and describes them in `t`. False when there are too
/// many taps or they reach too far for the integer path.
inline bool build_fixed_taps(double ax, double ay, double bx, double by, int na, int nb,
                             std::int32_t* xy, FixedTaps& t) {
  if (na * nb > kMaxFixedTaps) return false;
  constexpr double kFar = double(1 << 29);
  if (!(std::abs(ax) + std::abs(bx) < kFar / kFrac && std::abs(ay) + std::abs(by) < kFar / kFrac)) {
    return false;
  }
  auto round = [](double v) {  // half away from zero, as llround
    return static_cast<std::int32_t>(v < 0.0 ? v - 0.5 : v + 0.5);
  };
  t.xy = xy;
  t.n = na * nb;
  const double ua = 1.0 / na, ub = 1.0 / nb;
  const double Ax = ax * double(kFrac), Ay = ay * double(kFrac);
  const double Bx = bx * double(kFrac), By = by * double(kFrac);
  for (int q = 0; q < nb; ++q) {
    const double vb = (q + 0.5) * ub - 0.5;
    const double cx = vb * Bx, cy = vb * By;
    for (int p = 0; p < na; ++p, xy += 2) {
      const double va = (p + 0.5) * ua - 0.5;
      xy[0] = round(va * Ax + cx);
      xy[1] = round(va * Ay + cy);
    }
  }
  // The offsets are rounded affine functions of the grid: their extremes are at its corners.
  const std::int32_t* c[4] = {t.xy, t.xy + 2 * (na - 1), t.xy + 2 * (na * (nb - 1)),
                              t.xy + 2 * (na * nb - 1)};
  t.x_lo = std::min({c[0][0], c[1][0], c[2][0], c[3][0]});
  t.x_hi = std::max({c[0][0], c[1][0], c[2][0], c[3][0]});
  t.y_lo = std::min({c[0][1], c[1][1], c[2][1], c[3][1]});
  t.y_hi = std::max({c[0][1], c[1][1], c[2][1], c[3][1]});
  --t.x_lo, ++t.x_hi, --t.y_lo, ++t.y_hi;  // margin for rounding inside the grid
  t.scale = 1.0f / float(double(t.n) * double(1 << kWeightBits));
  return true;
}

#if defined(__SSE2__)
/// Bilinear sum (value * 2^14) of the RGB quad at p (row stride `stride` bytes) with fractions
/// fx, fy, as 32-bit lanes R, G, B, (junk): interpolated down the columns in 16 bits (at most
/// 255 * 128), then across. Same integers as bilinear_u8_fixed; reads one byte past each pixel.
inline __m128i bilinear_rgb_tap(const std::uint8_t* p, i64 stride, std::uint32_t fx,
                                std::uint32_t fy) {
  auto load = [](const std::uint8_t* q) {
    std::int32_t v;
    std::memcpy(&v, q, 4);
    return _mm_cvtsi32_si128(v);
  };
  const __m128i zero = _mm_setzero_si128();
  // 16-bit lanes r0 r1 g0 g1 b0 b1 . . for the upper and the lower row.
  const __m128i top = _mm_unpacklo_epi8(_mm_unpacklo_epi8(load(p), load(p + 3)), zero);
  const __m128i bot =
      _mm_unpacklo_epi8(_mm_unpacklo_epi8(load(p + stride), load(p + stride + 3)), zero);
  const __m128i col = _mm_add_epi16(
      _mm_slli_epi16(top, kFracBits),
      _mm_mullo_epi16(_mm_sub_epi16(bot, top), _mm_set1_epi16(static_cast<short>(fy))));
  return _mm_madd_epi16(col, _mm_set1_epi32(static_cast<int>((fx << 16) | (kFrac - fx))));
}

/// Stores R, G, B lanes scaled by `scale` (rounded) and an opaque alpha.
inline void store_rgb_scaled(__m128i acc, __m128 scale, std::uint8_t* o) {
  __m128i v = _mm_cvtps_epi32(_mm_mul_ps(_mm_cvtepi32_ps(acc), scale));
  v = _mm_packus_epi16(_mm_packs_epi32(v, v), v);
  const std::uint32_t rgba = std::uint32_t(_mm_cvtsi128_si32(v)) | 0xff000000u;
  std::memcpy(o, &rgba, 4);  // little-endian: R, G, B, A
}
#endif

/// The footprint supersampled on the integer path (8-bit opaque, bilinear taps, box weights) at
/// fixed-point X = x - 0.5, Y = y - 0.5 (kFracBits).
template <int C>
inline void supersample_u8(const Source<std::uint8_t, C>& s, i64 X, i64 Y, const FixedTaps& taps,
                           std::uint8_t* o) {
#if defined(__SSE2__)
  if constexpr (C == 3) {
    // Every tap's quad inside the image, with a row below the lower one (the 4-byte loads).
    if (X + taps.x_lo >= 0 && Y + taps.y_lo >= 0 && X + taps.x_hi < (s.w - 1) * i64{kFrac} &&
        Y + taps.y_hi < (s.h - 2) * i64{kFrac}) {
      const i64 stride = s.w * 3;
      __m128i acc = _mm_setzero_si128();
      const std::int32_t* d = taps.xy;
      for (int k = 0; k < taps.n; ++k, d += 2) {
        const i64 tx = X + d[0], ty = Y + d[1];
        const std::uint8_t* p = s.px + (ty >> kFracBits) * stride + (tx >> kFracBits) * 3;
        acc = _mm_add_epi32(acc, bilinear_rgb_tap(p, stride, std::uint32_t(tx) & (kFrac - 1),
                                                  std::uint32_t(ty) & (kFrac - 1)));
      }
      store_rgb_scaled(acc, _mm_set1_ps(taps.scale), o);
      return;
    }
  }
#endif
  std::uint32_t acc[C] = {};
  for (int k = 0; k < taps.n; ++k) {
    std::uint32_t v[C];
    bilinear_u8_fixed<C>(s, X + taps.xy[2 * k], Y + taps.xy[2 * k + 1], v);
    for (int c = 0; c < C; ++c) acc[c] += v[c];
  }
  const std::uint32_t n = std::uint32_t(taps.n) << kWeightBits;  // sums stay below 2^31
  for (int c = 0; c < C; ++c) o[c] = static_cast<std::uint8_t>((acc[c] + n / 2) / n);
  o[C] = 255;
}

/// A span of an affine source position on the integer path (8-bit opaque, bilinear taps): one
/// tap per pixel without `taps`, else the footprint. False when the span is too far out.
template <int C>
inline bool bilinear_u8_span(const Source<std::uint8_t, C>& s, double x, double y, double ax,
                             double ay, i64 n, const FixedTaps* taps, std::uint8_t* o) {
  constexpr double kOne = 4294967296.0;  // 32 fractional bits while stepping
  const double xe = x + double(n) * ax, ye = y + double(n) * ay;
  constexpr double kLimit = 1e9;
  if (!(std::abs(x) < kLimit && std::abs(y) < kLimit && std::abs(xe) < kLimit &&
        std::abs(ye) < kLimit)) {
    return false;
  }
  // 32 fractional bits while stepping; rounded to kFracBits by adding half a unit, then shifting.
  constexpr int shift = 32 - kFracBits;
  auto round = [](double v) {  // half away from zero, as llround, without a library call
    return static_cast<i64>(v < 0.0 ? v - 0.5 : v + 0.5);
  };
  i64 X = round((x - 0.5) * kOne) + (i64{1} << (shift - 1));
  i64 Y = round((y - 0.5) * kOne) + (i64{1} << (shift - 1));
  const i64 DX = round(ax * kOne), DY = round(ay * kOne);
  if (taps) {
    for (i64 i = 0; i < n; ++i, X += DX, Y += DY, o += C + 1) {
      supersample_u8<C>(s, X >> shift, Y >> shift, *taps, o);
    }
  } else {
    for (i64 i = 0; i < n; ++i, X += DX, Y += DY, o += C + 1) {
      bilinear_u8<C>(s, X >> shift, Y >> shift, o);
    }
  }
  return true;
}

}  // namespace detail
}  // namespace framefield
