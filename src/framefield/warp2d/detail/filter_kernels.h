#pragma once
/// \file filter_kernels.h
/// Internal to warp2d: the reconstruction kernels of ResampleOptions::interpolation (nearest,
/// bilinear, Catmull-Rom, Lanczos-3), the source image seen as T with C channels in
/// premultiplied alpha, and the float shading of one output pixel over its footprint
/// (supersampled parallelogram, box weights). This is the reference path every type and
/// kernel takes; the 8-bit paths (bilinear_u8.h, bilinear_alpha_u8.h) agree with it up to
/// rounding. Formulas: docs/resampling.md, "Filters".

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "framefield/core/image.h"
#include "framefield/warp2d/detail/warp_setup.h"
#include "framefield/warp2d/resample.h"

namespace framefield {
namespace detail {

/// Fractions closer than this to a tap are snapped to it, so a position on a pixel centre copies
/// that pixel exactly (identity warps are bit-exact, also for float and alpha).
constexpr double kSnap = 1e-4;

/// Integer channels are normalised by their maximum; float channels are used as they are.
template <class T>
struct PixelTraits {
  static constexpr float kMax = static_cast<float>(std::numeric_limits<T>::max());
  static float to_float(T v) { return float(v) * (1.0f / kMax); }
  static T from_float(float v) {
    v = std::min(std::max(v, 0.0f), 1.0f);
    return static_cast<T>(v * kMax + 0.5f);
  }
  static constexpr T opaque = std::numeric_limits<T>::max();
};
template <>
struct PixelTraits<float> {
  static float to_float(float v) { return v; }
  static float from_float(float v) { return v; }
  static constexpr float opaque = 1.0f;
};

struct NearestKernel {
  static constexpr int N = 1;
};
struct LinearKernel {
  static constexpr int N = 2;
  static void weights(float t, float* w) {
    w[0] = 1.0f - t;
    w[1] = t;
  }
};
/// Catmull-Rom (B = 0, C = 0.5): interpolating, reproduces linear functions.
struct CubicKernel {
  static constexpr int N = 4;
  static void weights(float t, float* w) {
    const float t2 = t * t, t3 = t2 * t;
    w[0] = 0.5f * (-t3 + 2.0f * t2 - t);
    w[1] = 0.5f * (3.0f * t3 - 5.0f * t2 + 2.0f);
    w[2] = 0.5f * (-3.0f * t3 + 4.0f * t2 + t);
    w[3] = 0.5f * (t3 - t2);
  }
};
/// Lanczos-3, weights normalised to sum 1.
struct LanczosKernel {
  static constexpr int N = 6;
  static void weights(float t, float* w) {
    if (t == 0.0f) {
      for (int n = 0; n < N; ++n) w[n] = n == 2 ? 1.0f : 0.0f;
      return;
    }
    constexpr double pi = 3.14159265358979323846;
    double sum = 0.0;
    double wd[N];
    for (int n = 0; n < N; ++n) {
      const double x = double(n - 2) - double(t);  // tap offset from the sample, |x| < 3
      const double px = pi * x;
      wd[n] = 3.0 * std::sin(px) * std::sin(px / 3.0) / (px * px);
      sum += wd[n];
    }
    for (int n = 0; n < N; ++n) w[n] = static_cast<float>(wd[n] / sum);
  }
};

/// The source image seen as T with C channels (1..4).
template <class T, int C>
struct Source {
  static constexpr bool has_alpha = C == 2 || C == 4;
  static constexpr int K = has_alpha ? C - 1 : C;  ///< colour channels
  static constexpr int CO = K + 1;                 ///< output channels
  const T* px = nullptr;
  i64 w = 0, h = 0;

  const T* at(i64 x, i64 y) const { return px + (y * w + x) * C; }
  i64 cx(i64 x) const { return x < 0 ? 0 : (x >= w ? w - 1 : x); }
  i64 cy(i64 y) const { return y < 0 ? 0 : (y >= h ? h - 1 : y); }
  /// The pixels (x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1), each clamped to the image.
  void clamped_quad(i64 x, i64 y, const T*& p00, const T*& p01, const T*& p10,
                    const T*& p11) const {
    const i64 x0 = cx(x), x1 = cx(x + 1), y0 = cy(y), y1 = cy(y + 1);
    p00 = at(x0, y0);
    p01 = at(x1, y0);
    p10 = at(x0, y1);
    p11 = at(x1, y1);
  }

  /// Premultiplied colour and alpha of one stored pixel.
  static void load(const T* p, float* v) {
    if constexpr (has_alpha) {
      const float a = PixelTraits<T>::to_float(p[C - 1]);
      for (int c = 0; c < K; ++c) v[c] = PixelTraits<T>::to_float(p[c]) * a;
      v[K] = a;
    } else {
      for (int c = 0; c < K; ++c) v[c] = PixelTraits<T>::to_float(p[c]);
      v[K] = 1.0f;
    }
  }
  /// Copies a stored pixel to the output (adding an opaque alpha when there is none).
  static void copy(const T* p, T* out) {
    for (int c = 0; c < C; ++c) out[c] = p[c];
    if constexpr (!has_alpha) out[K] = PixelTraits<T>::opaque;
  }
  /// Stores premultiplied colour and alpha, unpremultiplied.
  static void store(const float* v, T* out) {
    if constexpr (has_alpha) {
      const float a = v[K];
      if (!(a > 0.0f)) {
        for (int c = 0; c < CO; ++c) out[c] = T(0);
        return;
      }
      const float inv = 1.0f / a;
      for (int c = 0; c < K; ++c) out[c] = PixelTraits<T>::from_float(v[c] * inv);
      out[K] = PixelTraits<T>::from_float(a);
    } else {
      for (int c = 0; c < K; ++c) out[c] = PixelTraits<T>::from_float(v[c]);
      out[K] = PixelTraits<T>::opaque;
    }
  }
  static void zero(T* out) {
    for (int c = 0; c < CO; ++c) out[c] = T(0);
  }
  /// Multiplies the alpha of an output pixel by a coverage in [0, 1]; the colour, stored
  /// unpremultiplied, stays (as `store` keeps it under an alpha that rounds to 0). Zero
  /// coverage: transparent black, as outside the mesh.
  static void cover(T* out, float coverage) {
    if (!(coverage > 0.0f)) {
      zero(out);
      return;
    }
    out[K] = PixelTraits<T>::from_float(PixelTraits<T>::to_float(out[K]) * coverage);
  }
};

/// Where the taps of an N-tap kernel start for a sample at source position x, and the fraction.
template <int N>
inline void tap_origin(double x, i64& first, float& t) {
  const double f = x - 0.5;
  double fl = std::floor(f);
  double fr = f - fl;
  if (fr < kSnap) {
    fr = 0.0;
  } else if (fr > 1.0 - kSnap) {
    fr = 0.0;
    fl += 1.0;
  }
  first = static_cast<i64>(fl) - (N / 2 - 1);
  t = static_cast<float>(fr);
}

/// One kernel sample (premultiplied) at (x, y); interpolating kernels with more than two taps are
/// clamped to the range of the central 2 x 2 pixels (no overshoot).
template <class Kernel, class T, int C>
inline void kernel_sample(const Source<T, C>& s, double x, double y, float* v) {
  using S = Source<T, C>;
  constexpr int N = Kernel::N;
  i64 fx = 0, fy = 0;
  float tx = 0, ty = 0;
  tap_origin<N>(x, fx, tx);
  tap_origin<N>(y, fy, ty);
  float wx[N], wy[N];
  Kernel::weights(tx, wx);
  Kernel::weights(ty, wy);
  i64 xs[N];
  for (int n = 0; n < N; ++n) xs[n] = s.cx(fx + n) * C;
  float acc[S::CO] = {};
  float lo[S::CO], hi[S::CO];
  if constexpr (N > 2) {
    for (int c = 0; c < S::CO; ++c) {
      lo[c] = std::numeric_limits<float>::max();
      hi[c] = -std::numeric_limits<float>::max();
    }
  }
  for (int m = 0; m < N; ++m) {
    const T* row = s.px + s.cy(fy + m) * s.w * C;
    float racc[S::CO] = {};
    for (int n = 0; n < N; ++n) {
      float p[S::CO];
      S::load(row + xs[n], p);
      for (int c = 0; c < S::CO; ++c) racc[c] += wx[n] * p[c];
      if constexpr (N > 2) {
        if ((m == N / 2 - 1 || m == N / 2) && (n == N / 2 - 1 || n == N / 2)) {
          for (int c = 0; c < S::CO; ++c) {
            lo[c] = std::min(lo[c], p[c]);
            hi[c] = std::max(hi[c], p[c]);
          }
        }
      }
    }
    for (int c = 0; c < S::CO; ++c) acc[c] += wy[m] * racc[c];
  }
  for (int c = 0; c < S::CO; ++c) {
    if constexpr (N > 2) {
      v[c] = std::min(std::max(acc[c], lo[c]), hi[c]);
    } else {
      v[c] = acc[c];
    }
  }
}

/// Footprint of one output pixel: centre (x, y), axes a and b in the source, taps per axis.
struct Footprint {
  double x, y, ax, ay, bx, by;
  int na, nb;
};

/// Shades one output pixel.
template <class Kernel, class T, int C>
inline void shade_pixel(const Source<T, C>& s, const Footprint& f, T* out) {
  using S = Source<T, C>;
  if constexpr (Kernel::N == 1) {
    S::copy(s.at(s.cx(static_cast<i64>(std::floor(f.x))), s.cy(static_cast<i64>(std::floor(f.y)))),
            out);
  } else {
    if (f.na == 1 && f.nb == 1) {
      i64 fx = 0, fy = 0;
      float tx = 0, ty = 0;
      tap_origin<2>(f.x, fx, tx);
      tap_origin<2>(f.y, fy, ty);
      if (tx == 0.0f && ty == 0.0f) {  // on a pixel centre: exact copy
        S::copy(s.at(s.cx(fx), s.cy(fy)), out);
        return;
      }
      float v[S::CO];
      kernel_sample<Kernel>(s, f.x, f.y, v);
      S::store(v, out);
      return;
    }
    // Supersample the parallelogram footprint: na x nb taps on a regular grid, box weights.
    float acc[S::CO] = {};
    const double ua = 1.0 / f.na, ub = 1.0 / f.nb;
    for (int q = 0; q < f.nb; ++q) {
      const double vb = (q + 0.5) * ub - 0.5;
      for (int p = 0; p < f.na; ++p) {
        const double va = (p + 0.5) * ua - 0.5;
        float v[S::CO];
        kernel_sample<Kernel>(s, f.x + va * f.ax + vb * f.bx, f.y + va * f.ay + vb * f.by, v);
        for (int c = 0; c < S::CO; ++c) acc[c] += v[c];
      }
    }
    const float inv = 1.0f / float(f.na * f.nb);
    for (int c = 0; c < S::CO; ++c) acc[c] *= inv;
    S::store(acc, out);
  }
}

/// Calls fn.template operator()<T, C>() for the image's type and channel count.
template <class Fn>
void dispatch_pixel(const Image& image, Fn&& fn) {
  auto by_channels = [&](auto tag) {
    using T = decltype(tag);
    switch (image.channels) {
      case 1:
        fn.template operator()<T, 1>();
        break;
      case 2:
        fn.template operator()<T, 2>();
        break;
      case 3:
        fn.template operator()<T, 3>();
        break;
      default:
        fn.template operator()<T, 4>();
        break;
    }
  };
  visit_pixel_type(image.type, by_channels);
}

template <class Fn>
void dispatch_kernel(Interpolation interpolation, Fn&& fn) {
  switch (interpolation) {
    case Interpolation::nearest:
      fn(NearestKernel{});
      break;
    case Interpolation::linear:
      fn(LinearKernel{});
      break;
    case Interpolation::cubic:
      fn(CubicKernel{});
      break;
    case Interpolation::lanczos:
      fn(LanczosKernel{});
      break;
  }
}

}  // namespace detail
}  // namespace framefield
