#include "framefield/render/hatch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/primitives.h"
#include "framefield/render/hatch_shading.h"
#include "framefield/render/hatch_uv.h"
#ifdef FRAMEFIELD_HAVE_IMAGEIO
#include "framefield/imageio/png_io.h"
#endif

using namespace framefield;

namespace {

constexpr int kSize = 256;

Image grey_background(int w, int h, double level, PixelType type = PixelType::u8,
                      int channels = 1) {
  Image img(w, h, channels, type);
  for (size_t i = 0; i < img.pixel_count() * channels; ++i) {
    if (type == PixelType::u8)
      img.pixels<std::uint8_t>()[i] = static_cast<std::uint8_t>(255 * level);
    if (type == PixelType::u16)
      img.pixels<std::uint16_t>()[i] = static_cast<std::uint16_t>(65535 * level);
    if (type == PixelType::f32) img.pixels<float>()[i] = static_cast<float>(level);
  }
  return img;
}

// Frame given by its two world vectors (pixel coordinates), the same on every face.
FrameField constant_field(const TriMesh& mesh, const Vec2& v, const Vec2& w) {
  MatXd U(mesh.num_faces(), 3), V(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    U.row(f) << v(0), v(1), 0.0;
    V.row(f) << w(0), w(1), 0.0;
  }
  return frame_field_from_vectors(mesh, U, V);
}

// Ink (0 = background, 1 = black) of an RGB u8 picture drawn over a uniform grey.
std::vector<double> ink_of(const Image& img, double level) {
  std::vector<double> ink(img.pixel_count());
  const std::uint8_t* p = img.pixels<std::uint8_t>();
  for (size_t i = 0; i < ink.size(); ++i) {
    const double lum =
        (p[img.channels * i] + p[img.channels * i + 1] + p[img.channels * i + 2]) / (3 * 255.0);
    ink[i] = 1.0 - lum / level;
  }
  return ink;
}

// Mean ink along lines of direction `angle` (radians, pixel frame), as a function of
// the signed distance across them, in bins of 1 pixel (linear splatting); bins that
// see less than half the largest weight (the ends) are dropped. The border is skipped.
std::vector<double> profile(const std::vector<double>& ink, int w, int h, double angle) {
  const Vec2 n(-std::sin(angle), std::cos(angle));
  const double reach = std::hypot(w, h) / 2 + 2;
  const int nb = static_cast<int>(2 * reach) + 2;
  std::vector<double> sum(nb, 0.0), weight(nb, 0.0);
  for (int y = 8; y < h - 8; ++y)
    for (int x = 8; x < w - 8; ++x) {
      const double t = n.dot(Vec2(x + 0.5 - w / 2.0, y + 0.5 - h / 2.0)) + reach;
      const int b = static_cast<int>(std::floor(t));
      const double a = t - b;
      const double v = ink[static_cast<size_t>(y) * w + x];
      sum[b] += (1 - a) * v;
      weight[b] += 1 - a;
      sum[b + 1] += a * v;
      weight[b + 1] += a;
    }
  const double wmax = *std::max_element(weight.begin(), weight.end());
  std::vector<double> out;
  for (int b = 0; b < nb; ++b)
    if (weight[b] >= 0.5 * wmax) out.push_back(sum[b] / weight[b]);
  return out;
}

double variance(const std::vector<double>& v) {
  double m = 0, s = 0;
  for (double x : v) m += x;
  m /= v.size();
  for (double x : v) s += (x - m) * (x - m);
  return s / v.size();
}

// Period (pixels) of the profile: the highest maximum of its autocorrelation after
// its first negative value, among the lags up to twice the first maximum, refined by a parabola.
double period(const std::vector<double>& prof) {
  const int n = static_cast<int>(prof.size());
  double m = 0;
  for (double x : prof) m += x;
  m /= n;
  std::vector<double> ac(n / 2, 0.0);
  for (int lag = 0; lag < n / 2; ++lag) {
    for (int i = 0; i + lag < n; ++i) ac[lag] += (prof[i] - m) * (prof[i + lag] - m);
    ac[lag] /= (n - lag);
  }
  int lag = 1;
  while (lag < n / 2 - 1 && ac[lag] > 0) ++lag;
  int best = lag;
  for (int l = lag; l < n / 2 - 1; ++l) {
    if (ac[l] > ac[best]) best = l;
    if (ac[l] < 0 && ac[best] > 0 && l > 1.5 * best) break;
  }
  if (best <= 0 || best >= n / 2 - 1) return 0.0;
  const double a = ac[best - 1], b = ac[best], c = ac[best + 1];
  const double shift = (a - 2 * b + c) != 0 ? 0.5 * (a - c) / (a - 2 * b + c) : 0.0;
  return best + shift;
}

double angle_distance(double a, double b) {
  return std::abs(wrap_centered(a - b, kPi));
}

struct Family {
  double angle;    // direction of the lines
  double spacing;  // pixels between them
};

// The two families expected for the world frame (v, w) at spacing s.
std::vector<Family> expected_families(const Vec2& v, const Vec2& w, double s) {
  const double det = std::abs(v(0) * w(1) - v(1) * w(0));
  return {{std::atan2(v(1), v(0)), s * det / v.norm()},
          {std::atan2(w(1), w(0)), s * det / w.norm()}};
}

// The ink blurred by a Gaussian of `sigma` pixels (separable, clamped at the border).
std::vector<double> gaussian_blur(const std::vector<double>& in, int w, int h, double sigma) {
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> k(2 * r + 1);
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += k[i + r] = std::exp(-0.5 * i * i / (sigma * sigma));
  for (double& x : k) x /= sum;
  std::vector<double> tmp(in.size(), 0.0), out(in.size(), 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int i = -r; i <= r; ++i)
        tmp[static_cast<size_t>(y) * w + x] +=
            k[i + r] * in[static_cast<size_t>(y) * w + std::clamp(x + i, 0, w - 1)];
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int i = -r; i <= r; ++i)
        out[static_cast<size_t>(y) * w + x] +=
            k[i + r] * tmp[static_cast<size_t>(std::clamp(y + i, 0, h - 1)) * w + x];
  return out;
}

// Variance of the ink after averaging it along segments of `length` pixels at
// `angle`: large when strokes or lines run along that angle, small across.
// The taps are bilinear; pass ink blurred by about a pixel (gaussian_blur), else
// the response is biased towards 0 and 90 degrees: there the taps fall on pixel
// rows or columns and nothing is blurred across the lines, while at every other
// angle the bilinear taps blur across them and lower the variance.
double oriented_response(const std::vector<double>& ink, int w, int h, double angle,
                         double length) {
  const Vec2 d(std::cos(angle), std::sin(angle));
  auto at = [&](double x, double y) {
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double ax = x - x0, ay = y - y0;
    auto px = [&](int i, int j) { return ink[static_cast<size_t>(j) * w + i]; };
    return (1 - ay) * ((1 - ax) * px(x0, y0) + ax * px(x0 + 1, y0)) +
           ay * ((1 - ax) * px(x0, y0 + 1) + ax * px(x0 + 1, y0 + 1));
  };
  const int taps = static_cast<int>(length);
  const int margin = taps / 2 + 2;
  std::vector<double> blurred;
  for (int y = margin; y < h - margin; y += 2)
    for (int x = margin; x < w - margin; x += 2) {
      double sum = 0;
      for (int k = 0; k < taps; ++k) {
        const double t = k - 0.5 * (taps - 1);
        sum += at(x + t * d(0), y + t * d(1));
      }
      blurred.push_back(sum / taps);
    }
  return variance(blurred);
}

void expect_hatch_follows(const Image& img, double level, const std::vector<Family>& families,
                          const std::string& what, bool check_spacing = true,
                          double angle_tolerance_deg = 2.01, double dominance = 1.5) {
  const std::vector<double> ink = ink_of(img, level);
  const int w = static_cast<int>(img.width), h = static_cast<int>(img.height);
  const double length = 24.0;
  const std::vector<double> blurred = gaussian_blur(ink, w, h, 0.7);
  std::vector<double> response(180);
  for (int deg = 0; deg < 180; ++deg)
    response[deg] = oriented_response(blurred, w, h, deg * kPi / 180.0, length);
  double off = 0.0;
  for (int deg = 0; deg < 180; ++deg) {
    bool near = false;
    for (const Family& f : families)
      near = near || angle_distance(deg * kPi / 180.0, f.angle) < 15 * kPi / 180;
    if (!near) off = std::max(off, response[deg]);
  }
  for (const Family& f : families) {
    // The strongest direction within 12 degrees of the expected one.
    int best = -1;
    for (int deg = 0; deg < 180; ++deg)
      if (angle_distance(deg * kPi / 180.0, f.angle) < 12 * kPi / 180 &&
          (best < 0 || response[deg] > response[best]))
        best = deg;
    const double expected_deg = wrap_positive(f.angle, kPi) * 180 / kPi;
    EXPECT_LE(angle_distance(best * kPi / 180, f.angle) * 180 / kPi, angle_tolerance_deg)
        << what << ": lines expected at " << expected_deg << " degrees, strongest at " << best;
    EXPECT_GT(response[best], dominance * off)
        << what << ": no dominant lines at " << expected_deg << " degrees";
    if (check_spacing) {
      const double p = period(profile(ink, w, h, f.angle));
      EXPECT_NEAR(p, f.spacing, 0.1 * f.spacing)
          << what << ": spacing of the lines at " << expected_deg << " degrees";
    }
  }
}

double mean_ink(const Image& img, double level) {
  const std::vector<double> ink = ink_of(img, level);
  double s = 0;
  for (double x : ink) s += x;
  return s / ink.size();
}

/// Writes a picture for a person to look at (build/tests/render_pictures), where the codecs are built.
void save(const Image& img, const std::string& name) {
#ifdef FRAMEFIELD_HAVE_IMAGEIO
  std::filesystem::create_directories("render_pictures");
  write_png("render_pictures/" + name, img);
#else
  (void)img;
  (void)name;
#endif
}

HatchOptions coarse_only(HatchStyle style = HatchStyle::lines) {
  HatchOptions o;
  o.draw_fine = false;
  o.style = style;
  return o;
}

}  // namespace

TEST(HatchImage, IdentityFieldGivesASquareCrossHatchOfTheSpacing) {
  const TriMesh mesh = make_grid(8, 8, kSize, kSize);
  const Image bg = grey_background(kSize, kSize, 0.8);
  // The world identity frame (identity_frame_field is aligned with each face's first edge).
  const FrameField field = constant_field(mesh, Vec2(1, 0), Vec2(0, 1));
  const Image img = hatch_image(bg, mesh, field, coarse_only());
  EXPECT_EQ(img.width, kSize);
  EXPECT_EQ(img.height, kSize);
  EXPECT_EQ(img.channels, 3);
  EXPECT_EQ(img.type, PixelType::u8);
  expect_hatch_follows(img, 0.8, {{0.0, 16.0}, {0.5 * kPi, 16.0}}, "identity");
  save(img, "hatch_identity.png");
  save(hatch_image(bg, mesh, field), "hatch_identity_fine.png");
}

TEST(HatchImage, AnisotropicFieldGivesRectanglesTwiceAsWide) {
  const TriMesh mesh = make_grid(8, 8, kSize, kSize);
  const Image bg = grey_background(kSize, kSize, 0.8);
  const Vec2 v(2.0, 0.0), w(0.0, 1.0);
  const Image img = hatch_image(bg, mesh, constant_field(mesh, v, w), coarse_only());
  // Lines along x 16 px apart, lines along y 32 px apart.
  expect_hatch_follows(img, 0.8, {{0.0, 16.0}, {0.5 * kPi, 32.0}}, "diag(2, 1)");
  save(img, "hatch_diag21.png");
}

TEST(HatchImage, ShearedRotatedFieldFollowsTheFrameVectors) {
  const TriMesh mesh = make_grid(10, 10, kSize, kSize);
  const Image bg = grey_background(kSize, kSize, 0.8);
  const Vec2 v = 1.2 * Vec2(std::cos(0.5), std::sin(0.5)), w(-0.4, 1.1);
  const Image img = hatch_image(bg, mesh, constant_field(mesh, v, w), coarse_only());
  expect_hatch_follows(img, 0.8, expected_families(v, w, 16.0), "sheared");
  save(img, "hatch_sheared.png");
  HatchOptions o;
  save(hatch_image(bg, mesh, constant_field(mesh, v, w), o), "hatch_sheared_fine.png");
}

TEST(HatchImage, StrokesFollowTheFrameDirections) {
  const TriMesh mesh = make_grid(10, 10, kSize, kSize);
  const Image bg = grey_background(kSize, kSize, 0.8);
  const Vec2 v = 1.2 * Vec2(std::cos(0.5), std::sin(0.5)), w(-0.4, 1.1);
  const Image img =
      hatch_image(bg, mesh, constant_field(mesh, v, w), coarse_only(HatchStyle::strokes));
  expect_hatch_follows(img, 0.8, expected_families(v, w, 16.0), "strokes", false);
  save(img, "hatch_strokes_sheared.png");
  HatchOptions o;
  o.style = HatchStyle::strokes;
  save(hatch_image(bg, mesh, constant_field(mesh, Vec2(1, 0), Vec2(0, 1)), o),
       "hatch_strokes_identity.png");
}

TEST(HatchImage, InkDensityMatchesTheSpacingInBothStyles) {
  const TriMesh mesh = make_grid(8, 8, kSize, kSize);
  const Image bg = grey_background(kSize, kSize, 0.8);
  for (HatchStyle style : {HatchStyle::lines, HatchStyle::strokes})
    for (double sx : {1.0, 2.0}) {
      const HatchOptions o = coarse_only(style);
      const Image img = hatch_image(bg, mesh, constant_field(mesh, Vec2(sx, 0), Vec2(0, 1)), o);
      // Black lines of width w at spacings s and sx * s: coverage 1 - (1 - w/s)(1 - w/(sx s)).
      const double a = o.thick_width / o.spacing, b = o.thick_width / (sx * o.spacing);
      const double expected = 1.0 - (1.0 - a) * (1.0 - b);
      EXPECT_NEAR(mean_ink(img, 0.8), expected, 0.12 * expected)
          << (style == HatchStyle::lines ? "lines" : "strokes") << ", sx " << sx;
    }
}

TEST(HatchImage, DeformedFieldOverWarpedMeshIsSquare) {
  // The framewarp use: a field F = J^-1 on the source mesh; after the mesh is
  // mapped by J the field is J F = I, and its hatching must be square again.
  const TriMesh src = make_grid(12, 12, 180.0, 180.0);
  Mat2 J;
  J << 1.3, 0.4, -0.2, 0.9;
  MatXd V = src.V;
  for (int i = 0; i < V.rows(); ++i)
    V.row(i).head<2>() =
        (J * src.V.row(i).head<2>().transpose()).transpose() + Vec2(40, 60).transpose();
  const TriMesh dst = make_tri_mesh(V, src.F, "warped");
  const Mat2 Fs = J.inverse();
  const FrameField source_field = constant_field(src, Fs.col(0), Fs.col(1));
  MatXd U, W;
  frame_field_to_vectors(src, source_field, U, W);
  MatXd U2(U.rows(), 3), W2(W.rows(), 3);
  for (int f = 0; f < src.num_faces(); ++f) {
    U2.row(f) << (J * U.row(f).head<2>().transpose()).transpose(), 0.0;
    W2.row(f) << (J * W.row(f).head<2>().transpose()).transpose(), 0.0;
  }
  const FrameField moved = frame_field_from_vectors(dst, U2, W2);
  const Image bg = grey_background(kSize + 64, kSize + 64, 0.8);
  const Image img = hatch_image(bg, dst, moved, coarse_only());
  // Crop to the inside of the warped square (centre (193, 123)) for the measurement.
  const int n = 96;
  Image crop(n, n, 3, PixelType::u8);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      for (int c = 0; c < 3; ++c)
        crop.pixels<std::uint8_t>()[(y * n + x) * 3 + c] =
            img.pixels<std::uint8_t>()[((y + 75) * img.width + x + 145) * 3 + c];
  expect_hatch_follows(crop, 0.8, {{0.0, 16.0}, {0.5 * kPi, 16.0}}, "deformed");
  save(img, "hatch_deformed.png");
  save(hatch_image(grey_background(200, 200, 0.8), src, source_field, coarse_only()),
       "hatch_source.png");
}

TEST(HatchImage, BackgroundTypesAndAlpha) {
  const TriMesh mesh = make_grid(4, 4, 32, 32);  // covers only part of the image
  const FrameField field = identity_frame_field(mesh.num_faces());
  const Image u16 = hatch_image(grey_background(48, 40, 0.5, PixelType::u16), mesh, field);
  EXPECT_EQ(u16.channels, 3);
  EXPECT_EQ(u16.type, PixelType::u8);
  EXPECT_EQ(u16.width, 48);
  EXPECT_EQ(u16.height, 40);
  // Outside the mesh the background is kept.
  const std::uint8_t* p = u16.pixels<std::uint8_t>();
  EXPECT_NEAR(p[(38 * 48 + 46) * 3], 127.5, 1.0);
  const Image rgba = hatch_image(grey_background(48, 40, 0.5, PixelType::f32, 4), mesh, field);
  EXPECT_EQ(rgba.channels, 4);
  const std::uint8_t* q = rgba.pixels<std::uint8_t>();
  EXPECT_NEAR(q[(38 * 48 + 46) * 4 + 3], 127.5, 1.0);  // background alpha kept
  int opaque_ink = 0;
  for (size_t i = 0; i < rgba.pixel_count(); ++i)
    if (q[4 * i] == 0 && q[4 * i + 3] == 255) ++opaque_ink;
  EXPECT_GT(opaque_ink, 20);  // black line centres are opaque
}

TEST(HatchImage, BadInputThrowsNamingTheArgument) {
  const TriMesh mesh = make_grid(4, 4, 32, 32);
  const FrameField field = identity_frame_field(mesh.num_faces());
  const Image bg = grey_background(32, 32, 0.5);
  auto expect_message = [](auto&& call, const std::string& word) {
    try {
      call();
      ADD_FAILURE() << "no exception, expected one naming " << word;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  expect_message([&] { hatch_image(Image(), mesh, field); }, "background");
  Image short_data = bg;
  short_data.data.resize(10);
  expect_message([&] { hatch_image(short_data, mesh, field); }, "background");
  expect_message([&] { hatch_image(bg, mesh, identity_frame_field(5)); }, "field");
  FrameField nan_field = field;
  nan_field.theta(7) = std::nan("");
  expect_message([&] { hatch_image(bg, mesh, nan_field); }, "face 7");
  MatXd V = mesh.V;
  V(3, 2) = 1.0;
  const TriMesh bent = make_tri_mesh(V, mesh.F);
  expect_message([&] { hatch_image(bg, bent, field); }, "planar");
  HatchOptions o;
  o.spacing = -1;
  expect_message([&] { hatch_image(bg, mesh, field, o); }, "spacing");
  o = HatchOptions();
  o.fine_ratio = 0;
  expect_message([&] { hatch_image(bg, mesh, field, o); }, "fine_ratio");
}

TEST(HatchImage, ThreadsGiveTheSamePicture) {
  const TriMesh mesh = make_grid(9, 7, 300.0, 200.0);
  MatXd U(mesh.num_faces(), 3), V(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {  // a field that turns and changes size
    const double a = 0.05 * f;
    U.row(f) << std::cos(a), std::sin(a), 0.0;
    V.row(f) << -0.5 * std::sin(a), 1.5 * std::cos(a), 0.0;
  }
  const FrameField field = frame_field_from_vectors(mesh, U, V);
  const Image bg = grey_background(300, 200, 0.7, PixelType::u8, 3);
  HatchOptions o;
  o.threads = 1;
  const Image one = hatch_image(bg, mesh, field, o);
  for (int threads : {2, 3, 0}) {
    o.threads = threads;
    EXPECT_EQ(hatch_image(bg, mesh, field, o).data, one.data) << threads << " threads";
  }
  o.threads = -1;
  try {
    hatch_image(bg, mesh, field, o);
    FAIL() << "negative threads accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("threads"), std::string::npos) << e.what();
  }
}

TEST(HatchImage, PictureOptionsScaleWithTheDiagonal) {
  // 600 x 400 keeps the defaults; a larger picture scales spacing and widths by its
  // diagonal, so that shown at the same screen size both look alike.
  const HatchOptions small = picture_hatch_options(600, 400);
  EXPECT_NEAR(small.spacing, 16.0, 0.05);
  EXPECT_NEAR(small.thick_width, 1.6, 0.01);
  EXPECT_NEAR(small.thin_width, 0.8, 0.01);
  const HatchOptions large = picture_hatch_options(2048, 1152);
  const double k = std::hypot(2048.0, 1152.0) / std::hypot(600.0, 400.0);
  EXPECT_NEAR(large.spacing, k * small.spacing, 0.01 * k * small.spacing);
  EXPECT_NEAR(large.thick_width / large.spacing, small.thick_width / small.spacing, 1e-12);
  EXPECT_NEAR(large.thin_width / large.spacing, small.thin_width / small.spacing, 1e-12);
  EXPECT_EQ(large.fine_ratio, small.fine_ratio);
  // Tiny pictures keep at least half the default sizes.
  const HatchOptions tiny = picture_hatch_options(40, 30);
  EXPECT_DOUBLE_EQ(tiny.spacing, 8.0);
  EXPECT_DOUBLE_EQ(tiny.thick_width, 0.8);
  for (auto size : {std::pair<long, long>{0, 10}, {10, -1}})
    EXPECT_THROW(picture_hatch_options(size.first, size.second), InvalidInput);
}

TEST(HatchImage, LinesOfPictureOptionsAreTheSameFractionOfTheDiagonal) {
  // The measured spacing of the drawn lines over the picture's diagonal is the same
  // at 300 x 200 and at 1200 x 800.
  std::vector<double> fraction;
  for (int scale : {1, 4}) {
    const int w = 300 * scale, h = 200 * scale;
    const TriMesh mesh = make_grid(6, 4, w, h);
    HatchOptions o = picture_hatch_options(w, h);
    o.draw_fine = false;
    o.style = HatchStyle::lines;
    const Image img = hatch_image(grey_background(w, h, 0.8), mesh,
                                  constant_field(mesh, Vec2(1, 0), Vec2(0, 1)), o);
    const double p = period(profile(ink_of(img, 0.8), w, h, 0.0));
    fraction.push_back(p / std::hypot(w, h));
  }
  EXPECT_NEAR(fraction[1], fraction[0], 0.03 * fraction[0]);
  EXPECT_NEAR(fraction[0], 1.0 / 45.0, 0.1 / 45.0);
}

TEST(HatchImage, EqualsShadingEveryPixelInItsFace) {
  // Reference: for every pixel centre, the last face containing it (as hatch_image
  // lets later faces win), its hatch coordinates and HatchShader::shade, composited
  // over the background. Opaque 8-bit RGB and grey (the fast path) and RGBA.
  const int w = 160, h = 120;
  MatXd V = make_grid(5, 4, w, h).V;
  for (int i = 0; i < V.rows(); ++i) {  // irregular triangles, some pixels outside
    V(i, 0) += 7.0 * std::sin(1.3 * i);
    V(i, 1) += 5.0 * std::cos(0.7 * i);
  }
  const TriMesh mesh = make_tri_mesh(V, make_grid(5, 4, w, h).F);
  MatXd U(mesh.num_faces(), 3), W(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double a = 0.2 * f;
    U.row(f) << 0.8 * std::cos(a), 0.8 * std::sin(a), 0.0;
    W.row(f) << -std::sin(a + 0.3), std::cos(a + 0.3), 0.0;
  }
  const FrameField field = frame_field_from_vectors(mesh, U, W);
  HatchOptions o;
  o.spacing = 12.0;
  const HatchUV uv = hatch_uv(mesh, field, o.spacing);
  const HatchShader shader(o);
  for (int channels : {3, 1, 4}) {
    Image bg = grey_background(w, h, 0.6, PixelType::u8, channels);
    for (size_t i = 0; i < bg.data.size(); ++i)
      bg.data[i] = static_cast<std::uint8_t>(40 + i % 200);
    const Image img = hatch_image(bg, mesh, field, o);
    int worst = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Vec2 q(x + 0.5, y + 0.5);
        HatchInk ink;
        for (int f = mesh.num_faces() - 1; f >= 0; --f) {
          Vec2 p[3];
          for (int i = 0; i < 3; ++i) p[i] = mesh.V.row(mesh.F(f, i)).head<2>().transpose();
          Mat2 E;
          E << p[1] - p[0], p[2] - p[0];
          const Vec2 b = E.inverse() * (q - p[0]);
          if (b(0) < -1e-9 || b(1) < -1e-9 || b(0) + b(1) > 1.0 + 1e-9) continue;
          Vec2 u[2];
          Mat2 A[2];
          for (int l = 0; l < 2; ++l) {
            const MatXd& T = uv.layer[l].UV;
            Mat2 D;
            D << T(f, 2) - T(f, 0), T(f, 4) - T(f, 0), T(f, 3) - T(f, 1), T(f, 5) - T(f, 1);
            A[l] = D * E.inverse();
            u[l] = Vec2(T(f, 0), T(f, 1)) + A[l] * (q - p[0]);
          }
          ink = shader.shade(u, A);
          break;
        }
        const std::uint8_t* in = bg.pixels<std::uint8_t>() + (y * w + x) * channels;
        double rgb[3];
        for (int c = 0; c < 3; ++c) rgb[c] = in[channels == 1 ? 0 : c] / 255.0;
        const int n = channels == 4 ? 4 : 3;
        const std::uint8_t* out = img.pixels<std::uint8_t>() + (y * w + x) * n;
        if (channels == 4) {
          // Straight alpha: opaque ink over the pixel's own coverage.
          const double a = in[3] / 255.0, ink_a = 1.0 - (1.0 - ink.thin) * (1.0 - ink.thick);
          const double out_a = ink_a + a * (1.0 - ink_a);
          double ink_rgb[3] = {0.0, 0.0, 0.0};
          shader.composite(ink, ink_rgb);
          for (int c = 0; c < 3; ++c) rgb[c] = (ink_rgb[c] + rgb[c] * a * (1.0 - ink_a)) / out_a;
          worst = std::max(worst, std::abs(out[3] - static_cast<int>(std::lround(255.0 * out_a))));
        } else {
          shader.composite(ink, rgb);
        }
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::abs(out[c] - static_cast<int>(std::lround(255.0 * rgb[c]))));
      }
    EXPECT_LE(worst, 1) << channels << " channels";  // float ink against double
  }
}
