#include "framefield/imageio/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "framefield/core/error.h"

using namespace framefield;

namespace {

std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("framefield_image_io_test_" + name + "_" +
                    std::to_string(std::hash<std::string>{}(FRAMEFIELD_BIN_DIR)));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

Image random_image(std::int64_t w, std::int64_t h, int channels, PixelType type, unsigned seed) {
  Image im(w, h, channels, type);
  std::mt19937 rng(seed);
  if (type == PixelType::f32) {
    std::uniform_real_distribution<float> u(-0.5f, 4.0f);  // HDR values survive float formats
    std::uniform_real_distribution<float> a(0.0f, 1.0f);
    for (std::size_t k = 0; k < im.pixel_count() * channels; ++k) {
      const bool alpha = im.has_alpha() && int(k % channels) == channels - 1;
      im.pixels<float>()[k] = alpha ? a(rng) : u(rng);
    }
  } else {
    for (auto& b : im.data) b = static_cast<std::uint8_t>(rng());
  }
  return im;
}

int file_count(const std::filesystem::path& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

std::string data_file(const std::string& name) {
  return std::string(FRAMEFIELD_SOURCE_DIR) + "/tests/data/image/" + name;
}

}  // namespace

TEST(ImageIo, LosslessRoundTripsKeepTypeAndChannels) {
  const auto dir = scratch_dir("roundtrip");
  struct Case {
    std::string ext;
    PixelType type;
    int channels;
  };
  const Case cases[] = {
      {".png", PixelType::u8, 1},  {".png", PixelType::u8, 2},  {".png", PixelType::u8, 3},
      {".png", PixelType::u8, 4},  {".png", PixelType::u16, 1}, {".png", PixelType::u16, 4},
      {".exr", PixelType::f32, 1}, {".exr", PixelType::f32, 3}, {".exr", PixelType::f32, 4},
      {".tif", PixelType::f32, 4}, {".tif", PixelType::u16, 3}, {".tif", PixelType::u8, 2},
  };
  int n = 0;
  for (const Case& c : cases) {
    const Image im = random_image(13, 7, c.channels, c.type, 100 + n);
    const std::string path = (dir / ("im" + std::to_string(n++) + c.ext)).string();
    write_image(path, im);
    const Image back = read_image(path);
    EXPECT_EQ(back.width, 13) << path;
    EXPECT_EQ(back.height, 7) << path;
    EXPECT_EQ(back.channels, c.channels) << path;
    EXPECT_EQ(back.type, c.type) << path;
    if (c.ext == ".exr" && im.has_alpha()) {
      // OpenEXR stores premultiplied colour: straight colour comes back to float rounding.
      ASSERT_EQ(back.data.size(), im.data.size());
      int bad = 0;
      for (std::size_t k = 0; k < im.pixel_count() * c.channels; ++k) {
        const float want = im.pixels<float>()[k], got = back.pixels<float>()[k];
        bad += std::abs(want - got) > 1e-5f * (1.0f + std::abs(want));
      }
      EXPECT_EQ(bad, 0) << path;
    } else {
      EXPECT_EQ(back.data, im.data) << path;
    }
  }
  EXPECT_EQ(file_count(dir), n) << "no temporary files are left behind";
  std::filesystem::remove_all(dir);
}

TEST(ImageIo, OtherTypesAreConverted) {
  const Image half = read_image(data_file("half_rgb.exr"));
  EXPECT_EQ(half.type, PixelType::f32);
  EXPECT_EQ(half.channels, 3);
  EXPECT_EQ(half.width, 5);
  EXPECT_EQ(half.height, 3);
  EXPECT_EQ(half.pixels<float>()[0], 0.25f);
  EXPECT_EQ(half.pixels<float>()[1], 0.5f);
  EXPECT_EQ(half.pixels<float>()[2 * 3 + 1], 0.75f);
  const Image u32 = read_image(data_file("u32_grey.tif"));
  EXPECT_EQ(u32.type, PixelType::f32);
  EXPECT_EQ(u32.channels, 1);
  EXPECT_FLOAT_EQ(u32.pixels<float>()[3], 1.0f);
  EXPECT_NEAR(u32.pixels<float>()[1], 1.0 / 3.0, 1e-6);
}

TEST(ImageIo, FloatIntoPngBecomes16BitAndAlphaIntoJpegIsCompositedOverBlack) {
  const auto dir = scratch_dir("convert");
  Image f(4, 2, 1, PixelType::f32);
  for (int k = 0; k < 8; ++k) f.pixels<float>()[k] = k / 7.0f;
  write_image((dir / "f.png").string(), f);
  const Image p = read_image((dir / "f.png").string());
  EXPECT_EQ(p.type, PixelType::u16);
  EXPECT_EQ(p.pixels<std::uint16_t>()[0], 0);
  EXPECT_EQ(p.pixels<std::uint16_t>()[7], 65535);
  // Float pixels are linear light, PNG holds sRGB-encoded values (IEC 61966-2-1).
  const double srgb_3_7 = 1.055 * std::pow(3.0 / 7.0, 1.0 / 2.4) - 0.055;
  EXPECT_NEAR(p.pixels<std::uint16_t>()[3] / 65535.0, srgb_3_7, 1e-5);

  Image rgba(16, 16, 4, PixelType::u8);
  for (int k = 0; k < 256; ++k) {
    std::uint8_t* px = rgba.pixels<std::uint8_t>() + 4 * k;
    px[0] = 200, px[1] = 100, px[2] = 50, px[3] = k < 128 ? 255 : 0;
  }
  write_image((dir / "a.jpg").string(), rgba);
  const Image j = read_image((dir / "a.jpg").string());
  EXPECT_EQ(j.channels, 3);
  EXPECT_NEAR(j.pixels<std::uint8_t>()[0], 200, 6);
  EXPECT_NEAR(j.pixels<std::uint8_t>()[255 * 3], 0, 6) << "transparent pixels become black";
  std::filesystem::remove_all(dir);
}

TEST(ImageIo, MissingAndUnreadableFilesNameTheFile) {
  const auto dir = scratch_dir("errors");
  const std::string missing = (dir / "nope.png").string();
  try {
    read_image(missing);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string garbage = (dir / "garbage.png").string();
  {
    std::ofstream o(garbage);
    o << "this is not a PNG file at all";
  }
  try {
    read_image(garbage);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(garbage), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(ImageIo, AFailedWriteLeavesNoFileAndKeepsTheOldOne) {
  const auto dir = scratch_dir("failed");
  const Image small = random_image(4, 4, 3, PixelType::u8, 1);
  // Unknown format and missing directory.
  EXPECT_THROW(write_image((dir / "x.unknownformat").string(), small), IoError);
  EXPECT_THROW(write_image((dir / "no_such_dir" / "x.png").string(), small), IoError);
  EXPECT_THROW(write_image((dir / "noextension").string(), small), IoError);
  EXPECT_EQ(file_count(dir), 0);
  // JPEG cannot hold 70000 px (libjpeg would exit the process): refused, old file intact.
  const std::string target = (dir / "keep.jpg").string();
  write_image(target, small);
  const auto before = std::filesystem::file_size(target);
  const Image too_wide = random_image(70000, 1, 1, PixelType::u8, 2);
  try {
    write_image(target, too_wide);
    FAIL() << "a 70000 px wide JPEG was accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(target), std::string::npos) << e.what();
  }
  EXPECT_EQ(file_count(dir), 1);
  EXPECT_EQ(std::filesystem::file_size(target), before);
  EXPECT_EQ(read_image(target).width, 4) << "the old file is intact";
  // A failure after the pixels were written (the final rename onto a non-empty directory)
  // removes the temporary file.
  const auto blocker = dir / "blocked.png";
  std::filesystem::create_directories(blocker / "inside");
  EXPECT_THROW(write_image(blocker.string(), small), IoError);
  EXPECT_EQ(file_count(dir), 1) << "no temporary file is left";
  EXPECT_TRUE(std::filesystem::is_directory(blocker / "inside"));
  // Inconsistent images are refused before touching the disk.
  Image broken = small;
  broken.data.pop_back();
  EXPECT_THROW(write_image((dir / "b.png").string(), broken), InvalidInput);
  EXPECT_THROW(write_image((dir / "b.png").string(), Image()), InvalidInput);
  EXPECT_EQ(file_count(dir), 1);
  std::filesystem::remove_all(dir);
}

TEST(ImageIo, BinaryPnmRoundTripsExactly) {
  const auto dir = scratch_dir("pnm");
  struct Case {
    const char* name;
    int channels;
    PixelType type;
  };
  for (const Case& c :
       {Case{"grey8.pgm", 1, PixelType::u8}, Case{"rgb8.ppm", 3, PixelType::u8},
        Case{"grey16.pgm", 1, PixelType::u16}, Case{"rgb16.ppm", 3, PixelType::u16}}) {
    const Image im = random_image(37, 23, c.channels, c.type, 11);
    const std::string path = (dir / c.name).string();
    write_image(path, im);
    const Image back = read_image(path);
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 23);
    EXPECT_EQ(back.channels, c.channels);
    EXPECT_EQ(back.type, c.type);
    EXPECT_EQ(back.data, im.data) << c.name;
  }
  EXPECT_EQ(file_count(dir), 4);
}

TEST(ImageIo, PnmWithAlphaIsCompositedOverBlack) {
  const auto dir = scratch_dir("pnm_alpha");
  Image rgba(2, 1, 4, PixelType::u8);
  const std::uint8_t px[8] = {200, 100, 50, 255, 200, 100, 50, 0};
  std::copy(px, px + 8, rgba.data.begin());
  const std::string path = (dir / "a.ppm").string();
  write_image(path, rgba);
  const Image back = read_image(path);
  ASSERT_EQ(back.channels, 3);
  const std::vector<std::uint8_t> expected = {200, 100, 50, 0, 0, 0};
  EXPECT_EQ(back.data, expected);
}

TEST(ImageIo, TruncatedOrMalformedPnmNamesTheFile) {
  const auto dir = scratch_dir("pnm_bad");
  const std::string truncated = (dir / "truncated.ppm").string();
  std::ofstream(truncated, std::ios::binary) << "P6\n4 4\n255\n" << std::string(10, 'x');
  try {
    read_image(truncated);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated.ppm"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  const std::string header = (dir / "header.ppm").string();
  std::ofstream(header, std::ios::binary) << "P6\n4 x\n255\n";
  EXPECT_THROW(read_image(header), IoError);
}

TEST(ImageIo, AsciiPnmGoesThroughTheGeneralReader) {
  const auto dir = scratch_dir("pnm_ascii");
  const std::string path = (dir / "ascii.ppm").string();
  std::ofstream(path) << "P3\n2 1\n255\n255 0 0  0 128 255\n";
  const Image im = read_image(path);
  ASSERT_EQ(im.channels, 3);
  const std::vector<std::uint8_t> expected = {255, 0, 0, 0, 128, 255};
  EXPECT_EQ(im.data, expected);
}
