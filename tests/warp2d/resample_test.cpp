#include "framefield/warp2d/resample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>

#include "framefield/core/error.h"
#ifdef FRAMEFIELD_HAVE_IMAGEIO
#include "framefield/imageio/image_io.h"
#endif

using namespace framefield;

namespace {

/// A regular grid mesh over [x0, x0 + w] x [y0, y0 + h] with nx x ny cells, two faces per cell.
/// Interior vertices are moved by up to `jitter` of a cell.
struct Grid {
  MatXd V;
  MatXi F;
};
Grid grid_mesh(double x0, double y0, double w, double h, int nx, int ny, double jitter = 0.0,
               unsigned seed = 1) {
  Grid g;
  g.V.resize((nx + 1) * (ny + 1), 2);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      double x = x0 + w * i / nx, y = y0 + h * j / ny;
      if (i > 0 && i < nx && j > 0 && j < ny) {
        x += u(rng) * w / nx;
        y += u(rng) * h / ny;
      }
      g.V.row(j * (nx + 1) + i) << x, y;
    }
  }
  g.F.resize(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      if ((i + j) % 2 == 0) {  // alternate the diagonal
        g.F.row(f++) << a, b, d;
        g.F.row(f++) << a, d, c;
      } else {
        g.F.row(f++) << a, b, c;
        g.F.row(f++) << b, d, c;
      }
    }
  }
  return g;
}

Canvas canvas_of(std::int64_t w, std::int64_t h, double ox = 0.0, double oy = 0.0) {
  Canvas c;
  c.origin_x = ox;
  c.origin_y = oy;
  c.width = w;
  c.height = h;
  return c;
}

/// Channel value as a double normalised to [0, 1] (float as is).
double value(const Image& im, std::int64_t x, std::int64_t y, int c) {
  const std::size_t k = (static_cast<std::size_t>(y) * im.width + x) * im.channels + c;
  switch (im.type) {
    case PixelType::u8:
      return im.pixels<std::uint8_t>()[k] / 255.0;
    case PixelType::u16:
      return im.pixels<std::uint16_t>()[k] / 65535.0;
    case PixelType::f32:
      return im.pixels<float>()[k];
  }
  return 0.0;
}

Image random_image(std::int64_t w, std::int64_t h, int channels, PixelType type, unsigned seed) {
  Image im(w, h, channels, type);
  std::mt19937 rng(seed);
  if (type == PixelType::f32) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (std::size_t k = 0; k < im.pixel_count() * channels; ++k) im.pixels<float>()[k] = u(rng);
    if (im.has_alpha()) {
      for (std::size_t p = 0; p < im.pixel_count(); p += 7) {
        im.pixels<float>()[p * channels + channels - 1] = 0.0f;  // some fully transparent pixels
      }
    }
  } else {
    for (auto& b : im.data) b = static_cast<std::uint8_t>(rng());
  }
  return im;
}

double psnr(const std::vector<double>& a, const std::vector<double>& b) {
  double se = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) se += (a[k] - b[k]) * (a[k] - b[k]);
  return 10.0 * std::log10(1.0 / (se / double(a.size())));
}

/// A zone plate: cos of phase pi r^2 / n about the centre; local frequency r / n cycles/pixel.
Image zone_plate(int n) {
  Image im(n, n, 1, PixelType::f32);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double dx = x + 0.5 - n / 2.0, dy = y + 0.5 - n / 2.0;
      im.pixels<float>()[y * n + x] =
          float(0.5 + 0.5 * std::cos(3.14159265358979 * (dx * dx + dy * dy) / n));
    }
  }
  return im;
}

/// Exact average of the piecewise-constant source over [a, b) along one axis, as weights per
/// source pixel (edge pixels extend beyond the border, as the sampler clamps).
std::vector<std::pair<int, double>> box_weights(double a, double b, int n) {
  std::vector<std::pair<int, double>> w;
  for (int k = int(std::floor(a)); k < int(std::ceil(b)); ++k) {
    const double o = std::min<double>(b, k + 1) - std::max<double>(a, k);
    if (o > 0) w.push_back({std::min(std::max(k, 0), n - 1), o / (b - a)});
  }
  return w;
}

/// PSNR of a 4x shrink of a zone plate through a 2-face mesh (output offset (ox, oy) pixels)
/// against the exact box average of each output pixel's footprint.
/// With `rgb8` the plate is quantised to an 8-bit RGB image (the integer sampling path).
double zone_plate_psnr(bool antialias, double ox, double oy, Interpolation interp,
                       bool rgb8 = false) {
  const int n = 512, m = 128;
  Image src = zone_plate(n);
  Image rgb(n, n, 3, PixelType::u8);
  if (rgb8) {
    for (int p = 0; p < n * n; ++p) {
      const auto q = static_cast<std::uint8_t>(std::lround(src.pixels<float>()[p] * 255.0));
      src.pixels<float>()[p] = q / 255.0f;
      for (int c = 0; c < 3; ++c) rgb.pixels<std::uint8_t>()[3 * p + c] = q;
    }
  }
  MatXd S(4, 2), D(4, 2);
  S << 0, 0, n, 0, n, n, 0, n;
  D = S * 0.25;
  D.col(0).array() += ox;
  D.col(1).array() += oy;
  MatXi F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  ResampleOptions opt;
  opt.antialias = antialias;
  opt.interpolation = interp;
  const Image out = warp_image(rgb8 ? rgb : src, S, D, F, canvas_of(m, m), opt);
  std::vector<double> got, ref;
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < m; ++i) {
      if (value(out, i, j, out.channels - 1) == 0.0) continue;  // outside the shifted mesh
      const auto wx = box_weights(4 * (i - ox), 4 * (i + 1 - ox), n);
      const auto wy = box_weights(4 * (j - oy), 4 * (j + 1 - oy), n);
      double r = 0.0;
      for (auto [y, vy] : wy) {
        for (auto [x, vx] : wx) r += vx * vy * src.pixels<float>()[y * n + x];
      }
      ref.push_back(r);
      got.push_back(value(out, i, j, 0));
    }
  }
  EXPECT_GT(got.size(), std::size_t(m * (m - 2)));
  return psnr(got, ref);
}

std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("framefield_resample_test_" + name + "_" +
                    std::to_string(std::hash<std::string>{}(FRAMEFIELD_BIN_DIR)));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

/// Whether `out` is `src` exactly (colour bits) with a fully opaque alpha where `src` has none.
int mismatches_with_source(const Image& src, const Image& out) {
  const int expected_channels = src.has_alpha() ? src.channels : src.channels + 1;
  if (out.width != src.width || out.height != src.height || out.type != src.type ||
      out.channels != expected_channels) {
    return -1;
  }
  const int bpc = bytes_per_channel(src.type);
  int bad = 0;
  for (std::size_t p = 0; p < src.pixel_count(); ++p) {
    bad += std::memcmp(&src.data[p * src.channels * bpc], &out.data[p * out.channels * bpc],
                       src.channels * bpc) != 0;
    if (!src.has_alpha()) bad += value(out, p % src.width, p / src.width, src.channels) != 1.0;
  }
  return bad;
}

TEST(Resample, IdentityWarpIsPixelExactForEveryTypeAndChannelCount) {
  // Exactly, and as a solver returns it: border vertices 1e-10 px outside (and inside) the
  // image. Either way the canvas is the source's, and every pixel up to the last row and column
  // is an exact copy, fully opaque (no empty ring, no fractional coverage on the border).
  const int w = 37, h = 23;
  const Grid g = grid_mesh(0, 0, w, h, 5, 4, 0.3);
  MatXd rounded = g.V;
  for (int v = 0; v < rounded.rows(); ++v) {
    rounded(v, 0) += (v % 3 == 0 ? -1e-10 : 1e-10) + 3e-9 * std::sin(v);
    rounded(v, 1) += (v % 2 == 0 ? 2e-10 : -1e-10);
  }
  const Canvas canvas = bounding_canvas(rounded);
  EXPECT_EQ(canvas.origin_x, 0.0);
  EXPECT_EQ(canvas.origin_y, 0.0);
  EXPECT_EQ(canvas.width, w);
  EXPECT_EQ(canvas.height, h);
  for (PixelType type : {PixelType::u8, PixelType::u16, PixelType::f32}) {
    for (int channels = 1; channels <= 4; ++channels) {
      const Image src = random_image(w, h, channels, type, 7 + channels);
      for (Interpolation interp : {Interpolation::nearest, Interpolation::linear,
                                   Interpolation::cubic, Interpolation::lanczos}) {
        ResampleOptions opt;
        opt.interpolation = interp;
        const std::string what = "type " + std::to_string(int(type)) + " channels " +
                                 std::to_string(channels) + " interpolation " +
                                 std::to_string(int(interp));
        EXPECT_EQ(mismatches_with_source(src, warp_image(src, g.V, g.V, g.F, canvas_of(w, h), opt)),
                  0)
            << what;
        EXPECT_EQ(mismatches_with_source(src, warp_image(src, g.V, rounded, g.F, canvas, opt)), 0)
            << what << " (rounded off)";
      }
    }
  }
}

TEST(Resample, AlphaIsPremultipliedSoTransparentColourDoesNotBleed) {
  // Left: fully transparent red; one half-transparent green column; right: opaque green.
  const int w = 16, h = 8;
  Image src(w, h, 4, PixelType::u8);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = src.pixels<std::uint8_t>() + (y * w + x) * 4;
      if (x < 8) {
        p[0] = 255, p[1] = 0, p[2] = 0, p[3] = 0;
      } else {
        p[0] = 0, p[1] = 255, p[2] = 0, p[3] = x == 8 ? 128 : 255;
      }
    }
  }
  MatXd S(4, 2);
  S << 0, 0, w, 0, w, h, 0, h;
  MatXd D = S * 3.3;  // magnify: many output pixels mix the red and the green columns
  D.col(0).array() += 0.37;
  MatXi F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  for (Interpolation interp :
       {Interpolation::linear, Interpolation::cubic, Interpolation::lanczos}) {
    ResampleOptions opt;
    opt.interpolation = interp;
    const Image out = warp_image(src, S, D, F, bounding_canvas(D), opt);
    int mixed = 0, red = 0;
    for (std::int64_t y = 0; y < out.height; ++y) {
      for (std::int64_t x = 0; x < out.width; ++x) {
        const double a = value(out, x, y, 3);
        if (a > 0.0 && a < 0.49) ++mixed;
        if (a > 0.0 && (value(out, x, y, 0) > 1.5 / 255 || value(out, x, y, 1) < 0.99)) ++red;
      }
    }
    EXPECT_GT(mixed, 10) << "the test must sample across the transparent edge";
    EXPECT_EQ(red, 0) << "interpolation " << int(interp);
  }
}

TEST(Resample, ZonePlateShrinkMatchesTheExactBoxAverage) {
  const double aligned = zone_plate_psnr(true, 0.0, 0.0, Interpolation::linear);
  const double shifted = zone_plate_psnr(true, 0.3, 0.45, Interpolation::linear);
  const double shifted_cubic = zone_plate_psnr(true, 0.3, 0.45, Interpolation::cubic);
  const double aliased = zone_plate_psnr(false, 0.0, 0.0, Interpolation::linear);
  const double rgb8 = zone_plate_psnr(true, 0.3, 0.45, Interpolation::linear, true);
  const double rgb8_aliased = zone_plate_psnr(false, 0.3, 0.45, Interpolation::linear, true);
  const double aliased_shifted = zone_plate_psnr(false, 0.3, 0.45, Interpolation::linear);
  std::printf(
      "zone plate 4x shrink PSNR: aligned %.1f dB, shifted %.1f dB, shifted cubic %.1f dB,"
      " antialias off %.1f / %.1f dB\n",
      aligned, shifted, shifted_cubic, aliased, aliased_shifted);
  std::printf("8-bit RGB: shifted %.1f dB, antialias off %.1f dB\n", rgb8, rgb8_aliased);
  EXPECT_GE(rgb8, 25.0);
  EXPECT_LT(rgb8_aliased, 20.0);
  EXPECT_GE(aligned, 25.0);
  EXPECT_GE(shifted, 25.0);
  EXPECT_GE(shifted_cubic, 25.0);
  EXPECT_LT(aliased, 20.0);
  EXPECT_LT(aliased_shifted, 20.0);
}

TEST(Resample, ZonePlateShrinkThroughARotatedMeshIsFiltered) {
  // The footprint follows the Jacobian: a rotated 4x shrink must be filtered too. Reference:
  // the same image shrunk by the exact box average, then compared on a low-frequency basis by
  // checking the aliased energy: the warped output of a plate whose content is all above the
  // output Nyquist frequency must be nearly flat grey.
  const int n = 512;
  Image src(n, n, 1, PixelType::f32);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {  // 0.45 cycles/pixel: far above 1/8 after a 4x shrink
      src.pixels<float>()[y * n + x] =
          float(0.5 + 0.5 * std::cos(2 * 3.14159265358979 * 0.45 * (0.8 * x + 0.6 * y)));
    }
  }
  MatXd S(4, 2);
  S << 0, 0, n, 0, n, n, 0, n;
  const double c = std::cos(0.5), s = std::sin(0.5);
  MatXd D(4, 2);
  for (int v = 0; v < 4; ++v) {
    D(v, 0) = 0.25 * (c * S(v, 0) - s * S(v, 1));
    D(v, 1) = 0.25 * (s * S(v, 0) + c * S(v, 1));
  }
  MatXi F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  auto deviation = [&](bool antialias) {
    ResampleOptions opt;
    opt.antialias = antialias;
    const Image out = warp_image(src, S, D, F, bounding_canvas(D), opt);
    double se = 0.0;
    int count = 0;
    for (std::int64_t y = 0; y < out.height; ++y) {
      for (std::int64_t x = 0; x < out.width; ++x) {
        if (value(out, x, y, 1) == 0.0) continue;
        se += (value(out, x, y, 0) - 0.5) * (value(out, x, y, 0) - 0.5);
        ++count;
      }
    }
    return std::sqrt(se / count);
  };
  const double filtered = deviation(true), aliased = deviation(false);
  std::printf("rotated 4x shrink of a 0.45 c/px grating: rms %.4f filtered, %.4f aliased\n",
              filtered, aliased);
  EXPECT_LT(filtered, 0.05);
  EXPECT_GT(aliased, 0.1);
  EXPECT_GT(aliased, 3 * filtered);
}

TEST(Resample, CubicAndLanczosReproduceALinearRamp) {
  const int n = 64;
  Image src(n, n, 1, PixelType::f32);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) src.pixels<float>()[y * n + x] = float(0.01 * x + 0.004 * y);
  }
  const Grid g = grid_mesh(0, 0, n, n, 4, 4);
  MatXd D = g.V;
  const double c = std::cos(0.3) * 1.7, s = std::sin(0.3) * 1.7;
  for (int v = 0; v < D.rows(); ++v) {
    D(v, 0) = c * g.V(v, 0) - s * g.V(v, 1) + 0.21;
    D(v, 1) = s * g.V(v, 0) + c * g.V(v, 1) + 0.37;
  }
  const Canvas canvas = bounding_canvas(D);
  for (Interpolation interp :
       {Interpolation::linear, Interpolation::cubic, Interpolation::lanczos}) {
    ResampleOptions opt;
    opt.interpolation = interp;
    const Image out = warp_image(src, g.V, D, g.F, canvas, opt);
    double worst = 0.0;
    int checked = 0;
    for (std::int64_t y = 0; y < out.height; ++y) {
      for (std::int64_t x = 0; x < out.width; ++x) {
        // Source position of this output pixel (inverse of the similarity).
        const double px = canvas.origin_x + x + 0.5 - 0.21, py = canvas.origin_y + y + 0.5 - 0.37;
        const double k = c * c + s * s;
        const double sx = (c * px + s * py) / k, sy = (-s * px + c * py) / k;
        if (sx < 4 || sy < 4 || sx > n - 4 || sy > n - 4) continue;  // away from edge clamping
        const double expect = 0.01 * (sx - 0.5) + 0.004 * (sy - 0.5);
        worst = std::max(worst, std::abs(value(out, x, y, 0) - expect));
        ++checked;
      }
    }
    EXPECT_GT(checked, 5000);
    // Lanczos-3 is not exactly linear-precise: its first moment is off by up to 0.02 pixel,
    // i.e. 0.02 * (0.01 + 0.004) here; linear and Catmull-Rom are exact up to float rounding.
    const double tolerance = interp == Interpolation::lanczos ? 4e-4 : 2e-5;
    EXPECT_LT(worst, tolerance) << "interpolation " << int(interp);
  }
}

TEST(Resample, CubicAndLanczosDoNotOvershootAStep) {
  const int n = 16;
  Image src(n, n, 1, PixelType::f32);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) src.pixels<float>()[y * n + x] = x < n / 2 ? 0.0f : 1.0f;
  }
  MatXd S(4, 2);
  S << 0, 0, n, 0, n, n, 0, n;
  const MatXd D = S * 5.3;
  MatXi F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  for (Interpolation interp : {Interpolation::cubic, Interpolation::lanczos}) {
    ResampleOptions opt;
    opt.interpolation = interp;
    const Image out = warp_image(src, S, D, F, bounding_canvas(D), opt);
    float lo = 1.0f, hi = 0.0f;
    bool intermediate = false;
    for (std::size_t p = 0; p < out.pixel_count(); ++p) {
      const float v = out.pixels<float>()[2 * p];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      intermediate |= v > 0.1f && v < 0.9f;
    }
    EXPECT_TRUE(intermediate);
    EXPECT_GE(lo, 0.0f) << int(interp);
    EXPECT_LE(hi, 1.0f) << int(interp);
  }
}

TEST(Resample, ManySmallFacesCoverEveryPixelExactlyOnce) {
  // Jittered grid with pixel-aligned border: every pixel centre of the canvas is covered once.
  const Grid g = grid_mesh(0, 0, 97, 71, 40, 30, 0.3, 3);
  for (int f = 0; f < g.F.rows(); ++f) {  // a valid mesh: no fold-over
    const Eigen::RowVector2d a = g.V.row(g.F(f, 0)), b = g.V.row(g.F(f, 1)), c = g.V.row(g.F(f, 2));
    ASSERT_GT((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x(), 0.0) << "face " << f;
  }
  const std::vector<std::uint8_t> count = coverage_count(g.V, g.F, canvas_of(97, 71));
  int holes = 0, doubles = 0;
  for (auto c : count) holes += c == 0, doubles += c > 1;
  EXPECT_EQ(holes, 0);
  EXPECT_EQ(doubles, 0);

  // Vertices and edges exactly on pixel centres (ties everywhere), in both windings: interior
  // centres once, centres on the outer border at most once.
  Grid t = grid_mesh(0.5, 0.5, 60, 40, 30, 20);
  for (int flip = 0; flip < 2; ++flip) {
    if (flip) t.F.col(1).swap(t.F.col(2));
    const std::vector<std::uint8_t> c2 = coverage_count(t.V, t.F, canvas_of(64, 44));
    int interior_bad = 0, border_bad = 0;
    for (int y = 0; y < 44; ++y) {
      for (int x = 0; x < 64; ++x) {
        const int c = c2[y * 64 + x];
        const bool inside = x >= 1 && x <= 59 && y >= 1 && y <= 39;
        const bool border = ((x == 0 || x == 60) && y <= 40) || ((y == 0 || y == 40) && x <= 60);
        if (inside && c != 1) ++interior_bad;
        if (border && c > 1) ++border_bad;
        if (!inside && !border && c != 0) ++interior_bad;
      }
    }
    EXPECT_EQ(interior_bad, 0) << "flip " << flip;
    EXPECT_EQ(border_bad, 0) << "flip " << flip;
  }

  // A fan of thin faces around one vertex on a pixel centre.
  const int k = 50;
  MatXd V(k + 1, 2);
  MatXi F(k, 3);
  V.row(0) << 20.5, 20.5;
  for (int i = 0; i < k; ++i) {
    const double a = 2 * 3.14159265358979 * i / k;
    V.row(i + 1) << 20.5 + 18 * std::cos(a), 20.5 + 18 * std::sin(a);
    F.row(i) << 0, i + 1, (i + 1) % k + 1;
  }
  const std::vector<std::uint8_t> c3 = coverage_count(V, F, canvas_of(41, 41));
  int over = 0;
  for (auto c : c3) over += c > 1;
  EXPECT_EQ(over, 0);
  EXPECT_EQ(c3[20 * 41 + 20], 1) << "the shared vertex on a pixel centre is covered once";
}

TEST(Resample, OutsideTheMeshIsTransparentAndInsideIsOpaque) {
  const Image src = random_image(20, 20, 3, PixelType::u16, 5);
  MatXd S(3, 2), D(3, 2);
  S << 0, 0, 20, 0, 0, 20;
  D << 5, 5, 35, 8, 9, 30;
  MatXi F(1, 3);
  F << 0, 1, 2;
  ResampleOptions binary;  // alpha 1 where a pixel centre is covered, else 0
  binary.coverage_alpha = false;
  const Image out = warp_image(src, S, D, F, canvas_of(40, 40), binary);
  const std::vector<std::uint8_t> cover = coverage_count(D, F, canvas_of(40, 40));
  int wrong = 0, inside = 0;
  for (int p = 0; p < 40 * 40; ++p) {
    const std::uint16_t* o = out.pixels<std::uint16_t>() + p * 4;
    if (cover[p]) {
      ++inside;
      wrong += o[3] != 65535;
    } else {
      wrong += o[0] != 0 || o[1] != 0 || o[2] != 0 || o[3] != 0;
    }
  }
  EXPECT_GT(inside, 300);
  EXPECT_EQ(wrong, 0);
}

TEST(Resample, CanvasPlacement) {
  MatXd D(3, 2);
  D << -10.3, 5.7, 50.2, 40.0, 3.0, 12.0;
  const Canvas c = bounding_canvas(D);
  EXPECT_EQ(c.origin_x, -11.0);
  EXPECT_EQ(c.origin_y, 5.0);
  EXPECT_EQ(c.width, 62);
  EXPECT_EQ(c.height, 35);
  MatXd P(1, 2);
  P << 2.5, 3.5;
  const Canvas one = bounding_canvas(P);
  EXPECT_EQ(one.width, 1);
  EXPECT_EQ(one.height, 1);

  // A translated image on its bounding canvas is the source again; on the source canvas it is
  // shifted and transparent where nothing lands.
  const Image src = random_image(30, 20, 3, PixelType::u8, 9);
  const Grid g = grid_mesh(0, 0, 30, 20, 3, 2);
  MatXd moved = g.V;
  moved.col(0).array() += 12.0;
  moved.col(1).array() -= 7.0;
  const Image placed = warp_image(src, g.V, moved, g.F, bounding_canvas(moved));
  ASSERT_EQ(placed.width, 30);
  ASSERT_EQ(placed.height, 20);
  int bad = 0;
  for (int p = 0; p < 600; ++p) {
    for (int ch = 0; ch < 3; ++ch) bad += placed.data[p * 4 + ch] != src.data[p * 3 + ch];
  }
  EXPECT_EQ(bad, 0);
  const Image shifted = warp_image(src, g.V, moved, g.F, canvas_of(30, 20));
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 30; ++x) {
      const std::uint8_t* o = shifted.pixels<std::uint8_t>() + (y * 30 + x) * 4;
      const int sx = x - 12, sy = y + 7;
      if (sx >= 0 && sy < 20) {
        ASSERT_EQ(o[3], 255) << x << " " << y;
        ASSERT_EQ(o[1], src.data[(sy * 30 + sx) * 3 + 1]);
      } else {
        ASSERT_EQ(o[3], 0) << x << " " << y;
      }
    }
  }
}

TEST(Resample, WorksBeyond32767PixelsOnASide) {
  const std::int64_t w = 40000, h = 4;
  Image src(w, h, 3, PixelType::u8);
  for (std::int64_t x = 0; x < w; ++x) {
    for (std::int64_t y = 0; y < h; ++y) {
      std::uint8_t* p = src.pixels<std::uint8_t>() + (y * w + x) * 3;
      p[0] = std::uint8_t(x), p[1] = std::uint8_t(x >> 8), p[2] = std::uint8_t(y);
    }
  }
  MatXd S(4, 2);
  S << 0, 0, w, 0, w, h, 0, h;
  MatXi F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  const Image same = warp_image(src, S, S, F, bounding_canvas(S));
  ASSERT_EQ(same.width, w);
  int bad = 0;
  for (std::size_t p = 0; p < src.pixel_count(); ++p) {
    for (int c = 0; c < 3; ++c) bad += same.data[p * 4 + c] != src.data[p * 3 + c];
    bad += same.data[p * 4 + 3] != 255;
  }
  EXPECT_EQ(bad, 0);
  // Mirror in x: output pixel x shows source pixel w - 1 - x.
  MatXd M = S;
  M.col(0) = (double(w) - S.col(0).array()).matrix();
  const Image mirrored = warp_image(src, S, M, F, bounding_canvas(M));
  for (std::int64_t x : {std::int64_t{0}, std::int64_t{32767}, std::int64_t{33000}, w - 1}) {
    const std::int64_t sx = w - 1 - x;
    EXPECT_EQ(mirrored.data[(2 * w + x) * 4 + 0], std::uint8_t(sx));
    EXPECT_EQ(mirrored.data[(2 * w + x) * 4 + 1], std::uint8_t(sx >> 8));
  }
  const WarpMap map = rasterize_warp_map(S, M, F, bounding_canvas(M), w, h);
  EXPECT_FLOAT_EQ(map.xy[2 * (w + 33000)], float(w - 33000 - 0.5));
}

#ifdef FRAMEFIELD_HAVE_IMAGEIO
// Needs the codecs: the map goes through an OpenEXR file.
TEST(Resample, WarpMapRoundTripAndNearestLabelMask) {
  const int w = 64, h = 48;
  Grid g = grid_mesh(0, 0, w, h, 8, 6);
  MatXd D = g.V;
  for (int v = 0; v < D.rows(); ++v) {  // a bulge about the centre
    const double dx = g.V(v, 0) - 32, dy = g.V(v, 1) - 24, r = std::hypot(dx, dy);
    const double k = 1.0 + 0.4 * std::exp(-r * r / 300.0);
    D(v, 0) = 32 + k * dx + 3.0;
    D(v, 1) = 24 + k * dy;
  }
  const Canvas canvas = bounding_canvas(D);
  const WarpMap map = rasterize_warp_map(g.V, D, g.F, canvas, w, h);
  EXPECT_EQ(map.width, canvas.width);
  const auto dir = scratch_dir("map");
  const std::string path = (dir / "warp.exr").string();
  write_warp_map(path, map);
  const WarpMap back = read_warp_map(path);
  EXPECT_EQ(back.width, map.width);
  EXPECT_EQ(back.height, map.height);
  EXPECT_EQ(back.source_width, w);
  EXPECT_EQ(back.source_height, h);
  ASSERT_EQ(back.xy.size(), map.xy.size());
  EXPECT_EQ(std::memcmp(back.xy.data(), map.xy.data(), map.xy.size() * sizeof(float)), 0);
  int nan = 0;
  for (float v : map.xy) nan += std::isnan(v);
  EXPECT_GT(nan, 0) << "the bulged mesh leaves the canvas corners empty";

  // The map reproduces the direct warp (but for the coverage of the outline, which a map of
  // pixel centres does not hold).
  const Image photo = random_image(w, h, 3, PixelType::u8, 11);
  ResampleOptions binary;
  binary.coverage_alpha = false;
  const Image direct = warp_image(photo, g.V, D, g.F, canvas, binary);
  const Image via_map = apply_warp_map(photo, back);
  ASSERT_EQ(via_map.data.size(), direct.data.size());
  double diff = 0.0;
  int alpha_diff = 0;
  for (std::size_t k = 0; k < direct.data.size(); ++k) {
    diff += std::abs(int(direct.data[k]) - int(via_map.data[k]));
    if (k % 4 == 3) alpha_diff += direct.data[k] != via_map.data[k];
  }
  EXPECT_EQ(alpha_diff, 0);
  EXPECT_LT(diff / direct.data.size(), 1.0);

  // A label mask through the saved map with nearest: every value is an exact source label.
  Image labels(w, h, 1, PixelType::u16);
  const std::uint16_t ids[4] = {0, 3, 777, 65000};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      labels.pixels<std::uint16_t>()[y * w + x] = ids[(x / 9 + y / 7) % 4];
  }
  ResampleOptions nearest;
  nearest.interpolation = Interpolation::nearest;
  const Image mask = apply_warp_map(labels, back, nearest);
  ASSERT_EQ(mask.channels, 2);
  int wrong = 0, seen = 0;
  for (std::int64_t p = 0; p < mask.width * mask.height; ++p) {
    const std::uint16_t* o = mask.pixels<std::uint16_t>() + 2 * p;
    const float sx = back.xy[2 * p], sy = back.xy[2 * p + 1];
    if (std::isnan(sx)) {
      wrong += o[1] != 0;
      continue;
    }
    ++seen;
    const int x = std::min(w - 1, std::max(0, int(std::floor(sx))));
    const int y = std::min(h - 1, std::max(0, int(std::floor(sy))));
    wrong += o[0] != labels.pixels<std::uint16_t>()[y * w + x] || o[1] != 65535;
  }
  EXPECT_GT(seen, w * h / 2);
  EXPECT_EQ(wrong, 0);

  // Other sizes are refused; non-maps are refused.
  const Image small = random_image(w - 1, h, 3, PixelType::u8, 1);
  EXPECT_THROW(apply_warp_map(small, back), InvalidInput);
  write_image((dir / "photo.exr").string(), random_image(8, 8, 2, PixelType::f32, 2));
  EXPECT_THROW(read_warp_map((dir / "photo.exr").string()), IoError);
  EXPECT_THROW(read_warp_map((dir / "missing.exr").string()), IoError);
  EXPECT_THROW(write_warp_map((dir / "warp.png").string(), map), IoError);
  std::filesystem::remove_all(dir);
}
#endif  // FRAMEFIELD_HAVE_IMAGEIO

TEST(Resample, BadInputIsRefusedWithTheFunctionName) {
  const Image src = random_image(8, 8, 3, PixelType::u8, 1);
  MatXd V(3, 2);
  V << 0, 0, 8, 0, 0, 8;
  MatXi F(1, 3);
  F << 0, 1, 3;
  try {
    warp_image(src, V, V, F, canvas_of(8, 8));
    FAIL() << "bad index accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("warp_image"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("F(0, 2)"), std::string::npos);
  }
  F << 0, 1, 2;
  MatXd bad = V;
  bad(1, 1) = std::nan("");
  EXPECT_THROW(warp_image(src, V, bad, F, canvas_of(8, 8)), InvalidInput);
  EXPECT_THROW(warp_image(src, V, MatXd(2, 2), F, canvas_of(8, 8)), InvalidInput);
  EXPECT_THROW(warp_image(src, V, V, F, canvas_of(0, 8)), InvalidInput);
  EXPECT_THROW(warp_image(Image(), V, V, F, canvas_of(8, 8)), InvalidInput);
  Image five(4, 4, 5, PixelType::u8);
  EXPECT_THROW(warp_image(five, V, V, F, canvas_of(8, 8)), InvalidInput);
  ResampleOptions opt;
  opt.threads = -1;
  EXPECT_THROW(warp_image(src, V, V, F, canvas_of(8, 8), opt), InvalidInput);
  MatXd far = V;
  far(2, 0) = 1e9;
  EXPECT_THROW(warp_image(src, V, far, F, canvas_of(8, 8)), InvalidInput);
  EXPECT_THROW(bounding_canvas(MatXd(0, 2)), InvalidInput);
  EXPECT_THROW(rasterize_warp_map(V, V, F, canvas_of(8, 8), 0, 8), InvalidInput);
  WarpMap broken;
  broken.width = 4;
  broken.height = 4;
  broken.source_width = 8;
  broken.source_height = 8;
  EXPECT_THROW(apply_warp_map(src, broken), InvalidInput);

  // Sizes whose byte count wraps around 2^64: 2147380029 x 1431724848 16-bit RGB is
  // width * height * 6 = 11936 bytes after wrapping.
  Image huge;
  huge.width = 2147380029;
  huge.height = 1431724848;
  huge.channels = 3;
  huge.type = PixelType::u16;
  huge.data.resize(11936);
  try {
    warp_image(huge, V, V, F, canvas_of(8, 8));
    FAIL() << "a wrapped source size was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("too large"), std::string::npos) << e.what();
  }
  // A map recording that source size (as --map-in would read it) is refused the same way.
  WarpMap recorded;
  recorded.width = 4;
  recorded.height = 4;
  recorded.source_width = huge.width;
  recorded.source_height = huge.height;
  recorded.xy.assign(32, 1.5f);
  EXPECT_THROW(apply_warp_map(huge, recorded), InvalidInput);
  // A map whose width * height * 2 wraps to 0 floats, with no data.
  WarpMap wrapped;
  wrapped.width = std::int64_t{1} << 32;
  wrapped.height = std::int64_t{1} << 31;
  wrapped.source_width = 8;
  wrapped.source_height = 8;
  EXPECT_THROW(apply_warp_map(src, wrapped), InvalidInput);
}

TEST(Resample, RefusesAnImageWhoseSizeWrapsAround) {
  // An image whose header fields were set past its data: width x height x 6 wraps to 11936.
  Image tampered(1, 1, 3, PixelType::u16);
  tampered.data.assign(11936, 0);
  tampered.width = 2147380029;
  tampered.height = 1431724848;
  WarpMap map;
  map.width = 2;
  map.height = 2;
  map.source_width = tampered.width;
  map.source_height = tampered.height;
  map.xy = {1.0e9f, 1.0e9f, 2.0e9f, 1.0e9f, 1.0e9f, 1.3e9f, 2.0e9f, 1.3e9f};
  try {
    apply_warp_map(tampered, map);
    FAIL() << "a wrapped-around source size was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("too large"), std::string::npos) << e.what();
  }
}

TEST(Resample, ResultDoesNotDependOnTheThreadCount) {
  const Image src = random_image(200, 150, 4, PixelType::u8, 4);
  const Grid g = grid_mesh(0, 0, 200, 150, 20, 15, 0.4, 9);
  MatXd D = g.V * 0.7;
  ResampleOptions one, many;
  one.threads = 1;
  many.threads = 7;
  const Image a = warp_image(src, g.V, D, g.F, bounding_canvas(D), one);
  const Image b = warp_image(src, g.V, D, g.F, bounding_canvas(D), many);
  EXPECT_EQ(a.data, b.data);
}

TEST(Resample, EightBitAlphaFastPathMatchesTheFloatPath) {
  // 8-bit grey + alpha and RGBA with bilinear taps take a fast path; a u16 copy of the same image
  // (v * 257) takes the float path. Under a warp that both shrinks (footprint taps) and magnifies,
  // rescaled to 8 bits the two agree to within 1 level, also where the alpha is 0.
  const int w = 97, h = 83;
  const Grid g = grid_mesh(0, 0, w, h, 8, 7, 0.35, 3);
  MatXd D = g.V;
  for (int v = 0; v < D.rows(); ++v) {
    const double x = g.V(v, 0), y = g.V(v, 1);
    const double k =
        0.3 + 1.2 * x / w;  // the left shrinks (up to ~3 taps per axis), the right grows
    const double c = std::cos(0.35), s = std::sin(0.35);
    D(v, 0) = 5.3 + k * (c * x - s * y);
    D(v, 1) = 40.7 + k * (s * x + c * y) + 0.1 * x;
  }
  const Canvas canvas = bounding_canvas(D);
  const WarpMap map = rasterize_warp_map(g.V, D, g.F, canvas, w, h);
  for (int channels : {2, 4}) {
    Image src = random_image(w, h, channels, PixelType::u8, 20 + channels);
    std::uint8_t* p = src.pixels<std::uint8_t>();
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        std::uint8_t& a = p[(y * w + x) * channels + channels - 1];
        if ((x / 9 + y / 9) % 5 == 0 || (x + 3 * y) % 7 == 0) a = 0;  // transparent blocks, dots
        if ((x + y) % 11 == 0) a = 255;
        if ((x * 5 + y) % 13 == 0) a = 1 + (x + y) % 4;  // nearly transparent
      }
    }
    Image wide(w, h, channels, PixelType::u16);
    for (std::size_t k = 0; k < src.pixel_count() * channels; ++k) {
      wide.pixels<std::uint16_t>()[k] = std::uint16_t(p[k] * 257);
    }
    for (bool aa : {false, true}) {
      ResampleOptions opt;
      opt.antialias = aa;
      const Image fast[2] = {warp_image(src, g.V, D, g.F, canvas, opt),
                             apply_warp_map(src, map, opt)};
      const Image ref[2] = {warp_image(wide, g.V, D, g.F, canvas, opt),
                            apply_warp_map(wide, map, opt)};
      for (int m = 0; m < 2; ++m) {
        ASSERT_EQ(fast[m].channels, channels);
        ASSERT_EQ(fast[m].data.size() * 2, ref[m].data.size());
        int worst = 0, differ = 0, black = 0, transparent_mismatch = 0, partial = 0;
        const std::uint8_t* a = fast[m].pixels<std::uint8_t>();
        const std::uint16_t* b = ref[m].pixels<std::uint16_t>();
        for (std::size_t q = 0; q < fast[m].pixel_count(); ++q) {
          bool all_black = true, same = true;
          for (int c = 0; c < channels; ++c) {
            const std::size_t k = q * channels + c;
            const int d = std::abs(int(a[k]) - int(std::lround(b[k] / 257.0)));
            worst = std::max(worst, d);
            differ += d != 0;
            same = same && d == 0;
            all_black = all_black && a[k] == 0;
          }
          const int alpha = a[q * channels + channels - 1];
          if (alpha == 0) {
            // Zero premultiplied alpha stores black; an exact copy of a pixel centre (or an
            // alpha that rounds to 0) keeps its colour, as on the float path.
            transparent_mismatch += !same;
            black += all_black && !std::isnan(map.xy[2 * q]);  // inside the mesh
          }
          partial += alpha > 0 && alpha < 32;
        }
        const std::string what = "channels " + std::to_string(channels) + " antialias " +
                                 std::to_string(aa) + (m ? " map" : " mesh");
        EXPECT_LE(worst, 1) << what;
        EXPECT_LT(differ * 100, int(fast[m].pixel_count()) * channels) << what;  // under 1%
        EXPECT_GT(black, 100) << what;
        EXPECT_GT(partial, 100) << what << ": the test must sample nearly transparent pixels";
        EXPECT_EQ(transparent_mismatch, 0) << what;
      }
    }
  }
}

namespace {

using Polygon = std::vector<std::array<double, 2>>;

/// Area of a simple polygon clipped to the pixel square [x, x + 1] x [y, y + 1]
/// (Sutherland-Hodgman against the square's four sides).
double clipped_area(Polygon P, double x, double y) {
  auto clip = [&](int axis, double bound, bool keep_above) {
    Polygon out;
    for (std::size_t k = 0; k < P.size(); ++k) {
      const auto& a = P[k];
      const auto& b = P[(k + 1) % P.size()];
      const bool ia = keep_above ? a[axis] >= bound : a[axis] <= bound;
      const bool ib = keep_above ? b[axis] >= bound : b[axis] <= bound;
      if (ia) out.push_back(a);
      if (ia != ib) {
        const double t = (bound - a[axis]) / (b[axis] - a[axis]);
        out.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])});
      }
    }
    P = out;
  };
  clip(0, x, true);
  clip(0, x + 1, false);
  clip(1, y, true);
  clip(1, y + 1, false);
  double area = 0.0;
  for (std::size_t k = 0; k < P.size(); ++k) {
    const auto& a = P[k];
    const auto& b = P[(k + 1) % P.size()];
    area += a[0] * b[1] - a[1] * b[0];
  }
  return std::abs(0.5 * area);
}

/// The image of (x, y) under a rotation by `deg` about (cx, cy), an optional mirror in x, and a
/// shift.
std::array<double, 2> rigid(double x, double y, double deg, double cx, double cy, bool mirror,
                            double sx, double sy) {
  const double a = deg * 3.14159265358979323846 / 180.0, c = std::cos(a), s = std::sin(a);
  const double dx = mirror ? cx - x : x - cx, dy = y - cy;
  return {cx + c * dx - s * dy + sx, cy + s * dx + c * dy + sy};
}

/// A w x h image mesh rotated by 30 degrees about its centre (optionally mirrored), shifted by a
/// fraction of a pixel: deformed positions, the exact outline and the bounding canvas.
struct Rotated {
  MatXd D;
  Polygon outline;
  Canvas canvas;
};
Rotated rotated_30(const Grid& g, int w, int h, bool mirror) {
  auto move = [&](double x, double y) {
    return rigid(x, y, 30.0, w / 2.0, h / 2.0, mirror, 0.37, 0.21);
  };
  Rotated r;
  r.D = g.V;
  for (int v = 0; v < r.D.rows(); ++v) {
    const auto p = move(g.V(v, 0), g.V(v, 1));
    r.D(v, 0) = p[0];
    r.D(v, 1) = p[1];
  }
  for (auto [x, y] : {std::pair{0, 0}, {w, 0}, {w, h}, {0, h}}) r.outline.push_back(move(x, y));
  r.canvas = bounding_canvas(r.D);
  return r;
}

/// Largest representable step of a channel type (the tolerance of a stored alpha).
double level(PixelType type) {
  return type == PixelType::u8 ? 1.0 / 255 : type == PixelType::u16 ? 1.0 / 65535 : 1e-6;
}

}  // namespace

TEST(Resample, OutlineAlphaIsTheAnalyticCoverageOfTheWarpedImage) {
  // The image rotated by 30 degrees (and mirrored, with the faces given the other way round):
  // pixels the outline crosses have alpha = the exact covered fraction of their square, within
  // one level of the type; interior pixels are those of the binary path bit for bit, exterior
  // ones transparent. Interior edges of the (jittered) mesh leave no trace.
  const int w = 60, h = 40;
  const Grid g = grid_mesh(0, 0, w, h, 6, 4, 0.3, 2);
  for (bool mirror : {false, true}) {
    MatXi F = g.F;
    if (mirror) F.col(1).swap(F.col(2));
    const auto [D, outline, canvas] = rotated_30(g, w, h, mirror);
    for (PixelType type : {PixelType::u8, PixelType::u16, PixelType::f32}) {
      for (int channels = 1; channels <= 4; ++channels) {
        Image src = random_image(w, h, channels, type, 40 + channels);
        if (src.has_alpha()) {  // opaque here: the source's own alpha is the next test's
          for (std::size_t p = 0; p < src.pixel_count(); ++p) {
            const std::size_t k = p * channels + channels - 1;
            if (type == PixelType::u8) src.pixels<std::uint8_t>()[k] = 255;
            if (type == PixelType::u16) src.pixels<std::uint16_t>()[k] = 65535;
            if (type == PixelType::f32) src.pixels<float>()[k] = 1.0f;
          }
        }
        for (Interpolation interp : {Interpolation::nearest, Interpolation::linear,
                                     Interpolation::cubic, Interpolation::lanczos}) {
          ResampleOptions on, off;
          on.interpolation = off.interpolation = interp;
          off.coverage_alpha = false;
          const Image a = warp_image(src, g.V, D, F, canvas, on);
          const Image b = warp_image(src, g.V, D, F, canvas, off);
          const int oc = a.channels, bpc = bytes_per_channel(type);
          int partial = 0, bad_alpha = 0, bad_interior = 0, bad_colour = 0, stairs = 0;
          double worst = 0.0;
          for (std::int64_t y = 0; y < a.height; ++y) {
            for (std::int64_t x = 0; x < a.width; ++x) {
              const double cov = clipped_area(outline, canvas.origin_x + x, canvas.origin_y + y);
              const double alpha = value(a, x, y, oc - 1);
              const std::size_t at = std::size_t(y * a.width + x) * oc * bpc;
              if (cov > 1.0 - 1e-12) {
                bad_interior += std::memcmp(&a.data[at], &b.data[at], oc * bpc) != 0;
                continue;
              }
              worst = std::max(worst, std::abs(alpha - cov));
              bad_alpha += std::abs(alpha - cov) > level(type) + 1e-7;
              if (cov < 1e-12) continue;
              ++partial;
              stairs += value(b, x, y, oc - 1) != 0.0 && value(b, x, y, oc - 1) != 1.0;
              // Where a face covers the centre, the colour is the binary path's.
              if (value(b, x, y, oc - 1) > 0.0) {
                bad_colour += std::memcmp(&a.data[at], &b.data[at], (oc - 1) * bpc) != 0;
              }
            }
          }
          const std::string what =
              (mirror ? "mirrored, type " : "type ") + std::to_string(int(type)) + " channels " +
              std::to_string(channels) + " interpolation " + std::to_string(int(interp));
          EXPECT_GT(partial, 250) << what;  // about 1.4 per pixel of the 200 px perimeter
          EXPECT_EQ(stairs, 0) << what << ": the binary path must be 0 or 1";
          EXPECT_EQ(bad_alpha, 0) << what << ", worst |alpha - coverage| " << worst;
          EXPECT_EQ(bad_interior, 0) << what;
          EXPECT_EQ(bad_colour, 0) << what;
        }
      }
    }
  }
}

TEST(Resample, OutlinePixelsKeepTheColourOfTheImage) {
  // A flat colour rotated (and shrunk, so footprints are filtered): every pixel with any alpha
  // shows exactly that colour, also those whose centre falls outside the mesh (no black or
  // transparent colour bleeds in at the outline).
  const int w = 50, h = 30;
  const Grid g = grid_mesh(0, 0, w, h, 5, 3);
  for (double scale : {1.0, 0.4}) {
    MatXd D = g.V;
    for (int v = 0; v < D.rows(); ++v) {
      const auto p = rigid(scale * g.V(v, 0), scale * g.V(v, 1), 30.0, 0, 0, false, 0.3, 0.6);
      D(v, 0) = p[0];
      D(v, 1) = p[1];
    }
    for (PixelType type : {PixelType::u8, PixelType::u16, PixelType::f32}) {
      for (int channels : {1, 3, 4}) {
        Image src(w, h, channels, type);
        const double colour[4] = {0.8, 0.4, 0.2, 1.0};
        for (std::size_t p = 0; p < src.pixel_count(); ++p) {
          for (int c = 0; c < channels; ++c) {
            const double v = c == channels - 1 && channels == 4 ? 1.0 : colour[c];
            const std::size_t k = p * channels + c;
            if (type == PixelType::u8) src.pixels<std::uint8_t>()[k] = std::uint8_t(v * 255);
            if (type == PixelType::u16) src.pixels<std::uint16_t>()[k] = std::uint16_t(v * 65535);
            if (type == PixelType::f32) src.pixels<float>()[k] = float(v);
          }
        }
        const Image out = warp_image(src, g.V, D, g.F, bounding_canvas(D));
        int partial = 0, bled = 0;
        for (std::int64_t y = 0; y < out.height; ++y) {
          for (std::int64_t x = 0; x < out.width; ++x) {
            const double a = value(out, x, y, out.channels - 1);
            if (a == 0.0) continue;
            partial += a < 1.0;
            for (int c = 0; c + 1 < out.channels; ++c) {
              // Float sums of equal taps may round in the last bit.
              bled += std::abs(value(out, x, y, c) - value(src, 0, 0, c)) >
                      (type == PixelType::f32 ? 1e-6 : 0.0);
            }
          }
        }
        EXPECT_GT(partial, 50) << "scale " << scale;
        EXPECT_EQ(bled, 0) << "scale " << scale << " type " << int(type) << " channels "
                           << channels;
      }
    }
  }
}

TEST(Resample, SourceAlphaIsMultipliedByTheOutlineCoverage) {
  // RGBA and grey + alpha with their own (random) alpha: along the outline the stored alpha is
  // the source's sampled alpha times the coverage, the colour that of the binary path.
  const int w = 60, h = 40;
  const Grid g = grid_mesh(0, 0, w, h, 6, 4, 0.3, 2);
  const auto [D, outline, canvas] = rotated_30(g, w, h, false);
  for (PixelType type : {PixelType::u8, PixelType::u16, PixelType::f32}) {
    for (int channels : {2, 4}) {
      const Image src = random_image(w, h, channels, type, 60 + channels);
      ResampleOptions off;
      off.coverage_alpha = false;
      const Image a = warp_image(src, g.V, D, g.F, canvas);
      const Image b = warp_image(src, g.V, D, g.F, canvas, off);
      const int bpc = bytes_per_channel(type);
      int multiplied = 0, bad = 0;
      for (std::int64_t y = 0; y < a.height; ++y) {
        for (std::int64_t x = 0; x < a.width; ++x) {
          const double cov = clipped_area(outline, canvas.origin_x + x, canvas.origin_y + y);
          const double sampled = value(b, x, y, channels - 1);
          if (cov < 1e-12 || cov > 1.0 - 1e-12 || sampled == 0.0) continue;
          ++multiplied;
          // The exact product, rounded once to the type (plus the coverage's own error).
          bad += std::abs(value(a, x, y, channels - 1) - sampled * cov) > level(type) + 1e-7;
          const std::size_t at = std::size_t(y * a.width + x) * channels * bpc;
          bad += std::memcmp(&a.data[at], &b.data[at], (channels - 1) * bpc) != 0;
        }
      }
      EXPECT_GT(multiplied, 100);  // about half the outline pixels: those with covered centres
      EXPECT_EQ(bad, 0) << "type " << int(type) << " channels " << channels;
    }
  }
}

TEST(Resample, OutlineCoverageOfAHoleAndOfACanvasThatCutsTheImage) {
  // A frame-shaped mesh (a square hole in the middle), rotated, on a canvas that cuts off its
  // top-left part: the hole's outline is antialiased too, and the part of the outline outside
  // the canvas still counts for the pixels inside it.
  const int n = 64;
  Grid g = grid_mesh(0, 0, n, n, 8, 8);
  std::vector<int> keep;
  for (int f = 0; f < g.F.rows(); ++f) {
    const int cell = f / 2, cx = cell % 8, cy = cell / 8;
    if (!(cx >= 2 && cx < 6 && cy >= 2 && cy < 6)) keep.push_back(f);  // hole [16, 48]^2
  }
  MatXi F(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t k = 0; k < keep.size(); ++k) F.row(Eigen::Index(k)) = g.F.row(keep[k]);
  MatXd D = g.V;
  for (int v = 0; v < D.rows(); ++v) {
    const auto p = rigid(g.V(v, 0), g.V(v, 1), 30.0, 32.0, 32.0, false, 0.25, 0.5);
    D(v, 0) = p[0];
    D(v, 1) = p[1];
  }
  Polygon outer, hole;
  for (auto [x, y] : {std::pair{0, 0}, {n, 0}, {n, n}, {0, n}}) {
    outer.push_back(rigid(x, y, 30.0, 32.0, 32.0, false, 0.25, 0.5));
  }
  for (auto [x, y] : {std::pair{16, 16}, {48, 16}, {48, 48}, {16, 48}}) {
    hole.push_back(rigid(x, y, 30.0, 32.0, 32.0, false, 0.25, 0.5));
  }
  Canvas canvas = bounding_canvas(D);
  canvas.origin_x += 13.0;
  canvas.origin_y += 9.0;
  canvas.width -= 13;
  canvas.height -= 9;
  const Image src = random_image(n, n, 3, PixelType::u8, 8);
  const Image out = warp_image(src, g.V, D, F, canvas);
  int partial = 0, bad = 0, in_hole = 0;
  double worst = 0.0;
  for (std::int64_t y = 0; y < out.height; ++y) {
    for (std::int64_t x = 0; x < out.width; ++x) {
      const double px = canvas.origin_x + x, py = canvas.origin_y + y;
      const double cov = clipped_area(outer, px, py) - clipped_area(hole, px, py);
      const double alpha = value(out, x, y, 3);
      worst = std::max(worst, std::abs(alpha - cov));
      bad += std::abs(alpha - cov) > 1.0 / 255 + 1e-7;
      partial += cov > 1e-12 && cov < 1.0 - 1e-12;
      in_hole += clipped_area(hole, px, py) > 1e-12 && clipped_area(hole, px, py) < 1.0 - 1e-12;
    }
  }
  EXPECT_GT(partial, 200);
  EXPECT_GT(in_hole, 100);
  EXPECT_EQ(bad, 0) << "worst |alpha - coverage| " << worst;
}

TEST(Resample, FarAwayFacesAndFoldsKeepTheOutlineBounded) {
  // A square on its canvas plus a triangle far to its left (1e300 px, culled by the rasteriser):
  // the triangle's outline crosses the canvas rows but cancels in each, so the square comes out
  // as alone. A triangle soup with folds and both windings never leaves alpha outside [0, 1]
  // and does not depend on the thread count.
  const Image src = random_image(10, 10, 3, PixelType::u8, 4);
  MatXd S(7, 2), D(7, 2);
  S << 0, 0, 10, 0, 10, 10, 0, 10, 0, 0, 5, 5, 0, 10;
  D << 0, 0, 10, 0, 10, 10, 0, 10, -1e300, -3, -1e300, 14, -2, 5;
  MatXi F(3, 3), square(2, 3);
  F << 0, 1, 2, 0, 2, 3, 4, 5, 6;
  square << 0, 1, 2, 0, 2, 3;
  const Image with = warp_image(src, S, D, F, canvas_of(10, 10));
  const Image alone = warp_image(src, S.topRows(4), D.topRows(4), square, canvas_of(10, 10));
  EXPECT_EQ(mismatches_with_source(src, with), 0);
  EXPECT_EQ(with.data, alone.data);

  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-5.0, 45.0);
  MatXd V(60, 2), W(60, 2);
  for (int v = 0; v < 60; ++v) V.row(v) << u(rng), u(rng), W.row(v) << u(rng), u(rng);
  MatXi T(40, 3);
  for (int t = 0; t < 40; ++t) T.row(t) << t, (t * 7 + 1) % 60, (t * 13 + 5) % 60;
  const Image f32 = random_image(40, 40, 4, PixelType::f32, 3);
  ResampleOptions one, many;
  one.threads = 1;
  many.threads = 5;
  const Image a = warp_image(f32, V, W, T, canvas_of(40, 40), one);
  const Image b = warp_image(f32, V, W, T, canvas_of(40, 40), many);
  EXPECT_EQ(a.data, b.data);
  int out_of_range = 0;
  for (std::size_t p = 0; p < a.pixel_count(); ++p) {
    const float alpha = a.pixels<float>()[4 * p + 3];
    out_of_range += !(alpha >= 0.0f && alpha <= 1.0f);
  }
  EXPECT_EQ(out_of_range, 0);
}
