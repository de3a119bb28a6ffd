#pragma once
/// \file bilinear_alpha_u8.h
/// Internal to warp2d: the SSE2 path for 8-bit images with alpha (grey + alpha, RGBA) and
/// bilinear taps. Every tap is premultiplied exactly in integers, weighted in float, the
/// footprint accumulated and unpremultiplied once per output pixel, as shade_pixel with
/// LinearKernel does: the two agree up to rounding. Positions have 32 fractional bits (why:
/// docs/resampling.md, "8-bit paths"). Defines nothing without SSE2.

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

#if defined(__SSE2__)
// SSE2 path for 8-bit images with alpha (grey + alpha, RGBA) and bilinear taps. Every tap is
// premultiplied exactly in integers (colour * alpha, alpha * 255), weighted in float, the
// footprint accumulated, and the sum unpremultiplied once per output pixel, as the float path
// does (shade_pixel with LinearKernel): the two agree up to rounding. Positions have 32
// fractional bits, not the opaque path's 7: unpremultiplying divides by the interpolated alpha,
// which makes the colour of a mostly transparent pixel very sensitive to a position error (a
// 1/256-pixel shift between alphas 255 and 1 moves the colour by about 127 levels).
constexpr int kAlphaFracBits = 32;
constexpr double kAlphaOne = 4294967296.0;  // 2^kAlphaFracBits
constexpr i64 kAlphaFracMask = (i64{1} << kAlphaFracBits) - 1;
/// Fractions within kSnap of a pixel centre, in fixed point (as tap_origin).
constexpr i64 kAlphaSnapLo = static_cast<i64>(kSnap * kAlphaOne);
constexpr i64 kAlphaSnapHi = (i64{1} << kAlphaFracBits) - kAlphaSnapLo;
/// Largest |position| (source pixels) of the path: the fixed point stays far from overflow.
constexpr double kAlphaLimit = 1e9;

/// Fixed point (kAlphaFracBits) of x - 0.5; |x| < kAlphaLimit. Truncation: at most 2^-32 off.
inline i64 alpha_fixed(double x) {
  return static_cast<i64>((x - 0.5) * kAlphaOne);
}

/// Snaps a fraction within kSnap of a pixel centre onto it, as tap_origin.
inline i64 alpha_snap(i64 X) {
  const i64 f = X & kAlphaFracMask;
  if (f < kAlphaSnapLo) return X - f;
  if (f > kAlphaSnapHi) return X - f + (i64{1} << kAlphaFracBits);
  return X;
}

/// Premultiplies the 16-bit lanes of two pixels in one register: colour * alpha, alpha * 255.
template <int C>
inline __m128i premultiply_u16(__m128i v) {
  __m128i a;
  if constexpr (C == 4) {  // r0 g0 b0 a0 r1 g1 b1 a1
    a = _mm_shufflehi_epi16(_mm_shufflelo_epi16(v, _MM_SHUFFLE(3, 3, 3, 3)),
                            _MM_SHUFFLE(3, 3, 3, 3));
    a = _mm_or_si128(_mm_and_si128(a, _mm_set_epi16(0, -1, -1, -1, 0, -1, -1, -1)),
                     _mm_set_epi16(255, 0, 0, 0, 255, 0, 0, 0));
  } else {  // g0 a0 g1 a1 g2 a2 g3 a3
    a = _mm_shufflehi_epi16(_mm_shufflelo_epi16(v, _MM_SHUFFLE(3, 3, 1, 1)),
                            _MM_SHUFFLE(3, 3, 1, 1));
    a = _mm_or_si128(_mm_and_si128(a, _mm_set_epi16(0, -1, 0, -1, 0, -1, 0, -1)),
                     _mm_set_epi16(255, 0, 255, 0, 255, 0, 255, 0));
  }
  return _mm_mullo_epi16(v, a);  // at most 255 * 255: exact as unsigned 16 bits
}

/// The weighted premultiplied bilinear tap at fixed-point X = x - 0.5, Y = y - 0.5 (snapped).
/// RGBA: lanes R, G, B, A. Grey + alpha: lanes G, A of the left and of the right column, added
/// by store_alpha_u8. Units: colour * alpha and alpha * 255 (8-bit values). Clamp = false: the
/// quad is known to be inside the image.
template <int C, bool Clamp = true>
inline __m128 bilinear_alpha_tap(const Source<std::uint8_t, C>& s, i64 X, i64 Y) {
  const i64 xi = X >> kAlphaFracBits, yi = Y >> kAlphaFracBits;  // arithmetic shift: floor
  const float tx = float(X & kAlphaFracMask) * float(1.0 / kAlphaOne);
  const float ty = float(Y & kAlphaFracMask) * float(1.0 / kAlphaOne);
  const std::uint8_t *p00, *p01, *p10, *p11;
  if (!Clamp || (xi >= 0 && yi >= 0 && xi + 1 < s.w && yi + 1 < s.h)) {
    p00 = s.px + (yi * s.w + xi) * C;
    p01 = p00 + C;
    p10 = p00 + s.w * C;
    p11 = p10 + C;
  } else {
    s.clamped_quad(xi, yi, p00, p01, p10, p11);
  }
  auto load = [](const std::uint8_t* p) {
    std::int32_t q;
    std::memcpy(&q, p, 4);
    return _mm_cvtsi32_si128(q);
  };
  const __m128i zero = _mm_setzero_si128();
  const float wx0 = 1.0f - tx, wy0 = 1.0f - ty;
  if constexpr (C == 4) {
    const __m128i top =
        premultiply_u16<4>(_mm_unpacklo_epi8(_mm_unpacklo_epi32(load(p00), load(p01)), zero));
    const __m128i bot =
        premultiply_u16<4>(_mm_unpacklo_epi8(_mm_unpacklo_epi32(load(p10), load(p11)), zero));
    const __m128 q00 = _mm_cvtepi32_ps(_mm_unpacklo_epi16(top, zero));
    const __m128 q01 = _mm_cvtepi32_ps(_mm_unpackhi_epi16(top, zero));
    const __m128 q10 = _mm_cvtepi32_ps(_mm_unpacklo_epi16(bot, zero));
    const __m128 q11 = _mm_cvtepi32_ps(_mm_unpackhi_epi16(bot, zero));
    const __m128 a =
        _mm_add_ps(_mm_mul_ps(_mm_set1_ps(wx0), q00), _mm_mul_ps(_mm_set1_ps(tx), q01));
    const __m128 b =
        _mm_add_ps(_mm_mul_ps(_mm_set1_ps(wx0), q10), _mm_mul_ps(_mm_set1_ps(tx), q11));
    return _mm_add_ps(_mm_mul_ps(_mm_set1_ps(wy0), a), _mm_mul_ps(_mm_set1_ps(ty), b));
  } else {
    std::uint16_t q0, q1, q2, q3;
    std::memcpy(&q0, p00, 2);
    std::memcpy(&q1, p01, 2);
    std::memcpy(&q2, p10, 2);
    std::memcpy(&q3, p11, 2);
    const __m128i v = premultiply_u16<2>(_mm_unpacklo_epi8(
        _mm_set_epi16(0, 0, 0, 0, short(q3), short(q2), short(q1), short(q0)), zero));
    // Lanes 0..3: G, A of p00, p01; 4..7: of p10, p11.
    const __m128 top = _mm_cvtepi32_ps(_mm_unpacklo_epi16(v, zero));
    const __m128 bot = _mm_cvtepi32_ps(_mm_unpackhi_epi16(v, zero));
    const __m128 wx = _mm_set_ps(tx, tx, wx0, wx0);
    return _mm_mul_ps(
        wx, _mm_add_ps(_mm_mul_ps(_mm_set1_ps(wy0), top), _mm_mul_ps(_mm_set1_ps(ty), bot)));
  }
}

/// Stores an accumulated premultiplied footprint of n taps unpremultiplied, as Source::store
/// (zero alpha: transparent black).
template <int C>
inline void store_alpha_u8(__m128 acc, int n, std::uint8_t* o) {
  if constexpr (C == 4) {
    const float a = _mm_cvtss_f32(_mm_shuffle_ps(acc, acc, _MM_SHUFFLE(3, 3, 3, 3)));
    if (!(a > 0.0f)) {
      std::memset(o, 0, 4);
      return;
    }
    // colour * alpha / (alpha * 255) * 255 -> 8-bit colour; alpha * 255 / (255 n) -> 8-bit alpha.
    const float inv = 255.0f / a;
    __m128 v = _mm_mul_ps(acc, _mm_set_ps(1.0f / float(255 * n), inv, inv, inv));
    v = _mm_min_ps(_mm_max_ps(v, _mm_setzero_ps()), _mm_set1_ps(255.0f));
    __m128i q = _mm_cvttps_epi32(_mm_add_ps(v, _mm_set1_ps(0.5f)));
    q = _mm_packus_epi16(_mm_packs_epi32(q, q), q);
    const std::int32_t rgba = _mm_cvtsi128_si32(q);
    std::memcpy(o, &rgba, 4);
  } else {
    acc = _mm_add_ps(acc, _mm_movehl_ps(acc, acc));  // lanes G, A
    alignas(16) float v[4];
    _mm_store_ps(v, acc);
    const float a = v[1];
    if (!(a > 0.0f)) {
      o[0] = o[1] = 0;
      return;
    }
    v[0] *= 255.0f / a;
    v[1] = a / float(255 * n);
    for (int c = 0; c < 2; ++c) {
      o[c] = static_cast<std::uint8_t>(std::min(std::max(v[c], 0.0f), 255.0f) + 0.5f);
    }
  }
}

/// One output pixel of one bilinear tap at fixed-point X, Y (unsnapped).
template <int C>
inline void alpha_pixel_u8(const Source<std::uint8_t, C>& s, i64 X, i64 Y, std::uint8_t* o) {
  X = alpha_snap(X);
  Y = alpha_snap(Y);
  if (((X | Y) & kAlphaFracMask) == 0) {  // on a pixel centre: exact copy
    Source<std::uint8_t, C>::copy(s.at(s.cx(X >> kAlphaFracBits), s.cy(Y >> kAlphaFracBits)), o);
    return;
  }
  store_alpha_u8<C>(bilinear_alpha_tap<C>(s, X, Y), 1, o);
}

/// Footprint taps of the alpha path: offsets from the sample position in fixed point
/// (kAlphaFracBits), as x, y pairs, on the grid of shade_pixel.
inline void build_alpha_taps(double ax, double ay, double bx, double by, int na, int nb, i64* xy) {
  auto round = [](double v) {  // half away from zero, as llround, without a library call
    return static_cast<i64>(v < 0.0 ? v - 0.5 : v + 0.5);
  };
  const double ua = 1.0 / na, ub = 1.0 / nb;
  for (int q = 0; q < nb; ++q) {
    const double vb = (q + 0.5) * ub - 0.5;
    for (int p = 0; p < na; ++p, xy += 2) {
      const double va = (p + 0.5) * ua - 0.5;
      xy[0] = round((va * ax + vb * bx) * kAlphaOne);
      xy[1] = round((va * ay + vb * by) * kAlphaOne);
    }
  }
}

/// One supersampled output pixel at fixed-point X, Y with the na x nb taps at offsets xy.
template <int C>
inline void alpha_footprint_u8(const Source<std::uint8_t, C>& s, i64 X, i64 Y, const i64* xy,
                               int na, int nb, std::uint8_t* o) {
  const int n = na * nb;
  // The offsets are rounded affine functions of the grid: their extremes are at its corners.
  const i64* c[4] = {xy, xy + 2 * (na - 1), xy + 2 * (na * (nb - 1)), xy + 2 * (n - 1)};
  const i64 x_lo = std::min({c[0][0], c[1][0], c[2][0], c[3][0]}) - 1;
  const i64 x_hi = std::max({c[0][0], c[1][0], c[2][0], c[3][0]}) + 1;
  const i64 y_lo = std::min({c[0][1], c[1][1], c[2][1], c[3][1]}) - 1;
  const i64 y_hi = std::max({c[0][1], c[1][1], c[2][1], c[3][1]}) + 1;
  __m128 acc = _mm_setzero_ps();
  // Every quad inside the image, also after snapping up a pixel.
  if (X + x_lo >= 0 && Y + y_lo >= 0 && ((X + x_hi) >> kAlphaFracBits) + 2 < s.w &&
      ((Y + y_hi) >> kAlphaFracBits) + 2 < s.h) {
    for (int k = 0; k < n; ++k, xy += 2) {
      acc = _mm_add_ps(
          acc, bilinear_alpha_tap<C, false>(s, alpha_snap(X + xy[0]), alpha_snap(Y + xy[1])));
    }
  } else {
    for (int k = 0; k < n; ++k, xy += 2) {
      acc = _mm_add_ps(acc, bilinear_alpha_tap<C>(s, alpha_snap(X + xy[0]), alpha_snap(Y + xy[1])));
    }
  }
  store_alpha_u8<C>(acc, n, o);
}

/// Whether a footprint of the alpha path stays within its fixed-point range.
inline bool alpha_path_fits(double x, double y, double ax, double ay, double bx, double by) {
  return std::abs(x) + std::abs(ax) + std::abs(bx) < kAlphaLimit &&
         std::abs(y) + std::abs(ay) + std::abs(by) < kAlphaLimit;
}
#endif

}  // namespace detail
}  // namespace framefield
