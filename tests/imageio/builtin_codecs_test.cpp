// The PNG and JPEG codecs built in (png_io.h, jpeg_io.h) against the general reader
// (OpenImageIO): the same pixels, type, channels and profile for every variant they take, the
// variants they decline still read through the general reader, and a header that its bytes
// cannot hold.

#include <gtest/gtest.h>
#include <png.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/image.h"
#include "framefield/imageio/image_io.h"
#include "test_files.h"

namespace framefield {
namespace {

namespace fs = std::filesystem;

ImageReadOptions general_reader() {
  ImageReadOptions o;
  o.builtin_codecs = false;
  return o;
}

void expect_same(const Image& a, const Image& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.channels, b.channels);
  ASSERT_EQ(a.type, b.type);
  EXPECT_EQ(a.icc_profile, b.icc_profile);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) differ += a.data[i] != b.data[i];
  EXPECT_EQ(differ, 0u) << "bytes that differ";
}

/// A PNG written with libpng as asked: colour type, bit depth, interlace, a palette with or
/// without transparency, tRNS on grey or RGB.
struct PngSpec {
  int colour = PNG_COLOR_TYPE_RGB;
  int depth = 8;
  bool interlaced = false;
  bool trns = false;
  int width = 13, height = 7;
};

std::string write_test_png(const fs::path& path, const PngSpec& s) {
  FILE* f = std::fopen(path.c_str(), "wb");
  EXPECT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    ADD_FAILURE() << "libpng failed writing the test file";
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return path.string();
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, s.width, s.height, s.depth, s.colour,
               s.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::vector<png_color> palette;
  std::vector<png_byte> alpha;
  if (s.colour == PNG_COLOR_TYPE_PALETTE) {
    for (int i = 0; i < (1 << std::min(s.depth, 8)); ++i) {
      palette.push_back({static_cast<png_byte>(i * 37), static_cast<png_byte>(255 - i * 11),
                         static_cast<png_byte>(i * 5)});
      alpha.push_back(static_cast<png_byte>(255 - i * 23));
    }
    png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
    if (s.trns) png_set_tRNS(png, info, alpha.data(), static_cast<int>(alpha.size()), nullptr);
  } else if (s.trns) {
    png_color_16 key{};
    key.gray = 3;
    key.red = 3;
    key.green = 4;
    key.blue = 5;
    png_set_tRNS(png, info, nullptr, 0, &key);
  }
  png_write_info(png, info);
  const int channels = png_get_channels(png, info);
  const std::size_t row_bytes = (static_cast<std::size_t>(s.width) * channels * s.depth + 7) / 8;
  std::vector<png_byte> row(row_bytes);
  const int passes = png_set_interlace_handling(png);
  for (int pass = 0; pass < passes; ++pass) {
    for (int y = 0; y < s.height; ++y) {
      for (std::size_t k = 0; k < row_bytes; ++k) row[k] = static_cast<png_byte>(k * 29 + y * 71);
      if (s.colour == PNG_COLOR_TYPE_PALETTE && s.depth == 8)
        for (auto& v : row) v = static_cast<png_byte>(v % palette.size());
      png_write_row(png, row.data());
    }
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
  return path.string();
}

TEST(BuiltinCodecs, EveryPngVariantReadsAsTheGeneralReaderReadsIt) {
  const fs::path dir = test::scratch_folder();
  const struct {
    const char* name;
    PngSpec spec;
  } variants[] = {
      {"grey8", {PNG_COLOR_TYPE_GRAY, 8}},
      {"grey_alpha8", {PNG_COLOR_TYPE_GRAY_ALPHA, 8}},
      {"rgb8", {PNG_COLOR_TYPE_RGB, 8}},
      {"rgba8", {PNG_COLOR_TYPE_RGB_ALPHA, 8}},
      {"grey16", {PNG_COLOR_TYPE_GRAY, 16}},
      {"rgb16", {PNG_COLOR_TYPE_RGB, 16}},
      {"rgba16", {PNG_COLOR_TYPE_RGB_ALPHA, 16}},
      {"palette8", {PNG_COLOR_TYPE_PALETTE, 8}},
      {"palette4", {PNG_COLOR_TYPE_PALETTE, 4}},
      {"palette_alpha", {PNG_COLOR_TYPE_PALETTE, 8, false, true}},
      {"interlaced_rgb", {PNG_COLOR_TYPE_RGB, 8, true}},
      {"interlaced_rgba16", {PNG_COLOR_TYPE_RGB_ALPHA, 16, true}},
      // Declined by the built-in reader, so read by the general one either way.
      {"grey1", {PNG_COLOR_TYPE_GRAY, 1}},
      {"grey_key", {PNG_COLOR_TYPE_GRAY, 8, false, true}},
      {"rgb_key", {PNG_COLOR_TYPE_RGB, 8, false, true}},
  };
  for (const auto& v : variants) {
    SCOPED_TRACE(v.name);
    const std::string path = write_test_png(dir / (std::string(v.name) + ".png"), v.spec);
    expect_same(read_image(path), read_image(path, general_reader()));
  }
  fs::remove_all(dir);
}

TEST(BuiltinCodecs, BundledPhotosReadAsTheGeneralReaderReadsThem) {
  const std::string root = FRAMEFIELD_SOURCE_DIR;
  for (const std::string name : {"images/astronaut.png", "images/camera.png", "images/coffee.png",
                                 "images/rocket.jpg", "tests/data/image/orientation_6.jpg"}) {
    SCOPED_TRACE(name);
    expect_same(read_image(root + "/" + name), read_image(root + "/" + name, general_reader()));
  }
}

TEST(BuiltinCodecs, WrittenFilesReadBackAsTheGeneralReaderReadsThem) {
  // (Profiles through both writers: ImageColour.IccProfileIsCarriedThroughPngJpegAndTiff.)
  const fs::path dir = test::scratch_folder();
  for (const PixelType type : {PixelType::u8, PixelType::u16}) {
    for (int channels = 1; channels <= 4; ++channels) {
      Image im(9, 5, channels, type);
      for (std::size_t i = 0; i < im.data.size(); ++i) im.data[i] = static_cast<std::uint8_t>(i * 7);
      const std::string path = (dir / ("w" + std::to_string(channels) + ".png")).string();
      write_image(path, im);
      const Image back = read_image(path);
      expect_same(back, im);
      expect_same(back, read_image(path, general_reader()));
    }
  }
  Image rgb(40, 24, 3, PixelType::u8);
  for (std::size_t i = 0; i < rgb.data.size(); ++i) rgb.data[i] = static_cast<std::uint8_t>(i % 251);
  const std::string jpg = (dir / "w.jpg").string();
  write_image(jpg, rgb);
  const Image back = read_image(jpg);
  EXPECT_EQ(back.width, 40);
  EXPECT_EQ(back.channels, 3);
  expect_same(back, read_image(jpg, general_reader()));
  // A profile with the right colour space whose body is broken is left out of the PNG; the
  // picture is written.
  std::vector<std::uint8_t> broken(132, 0);
  broken[16] = 'R', broken[17] = 'G', broken[18] = 'B', broken[19] = ' ';
  rgb.icc_profile = broken;
  const std::string png = (dir / "broken_profile.png").string();
  write_image(png, rgb);
  EXPECT_TRUE(read_image(png).icc_profile.empty());
  EXPECT_EQ(read_image(png).width, 40);
  fs::remove_all(dir);
}

TEST(BuiltinCodecs, AHeaderItsBytesCannotHoldIsRefusedBeforeAllocating) {
  const fs::path dir = test::scratch_folder();
  // A real 16000 x 16000 RGB header (under the pixel limit) on a file of a few hundred bytes:
  // 768 MB of pixels that no deflate stream of that size decodes to.
  PngSpec spec{PNG_COLOR_TYPE_RGB, 8};
  spec.width = 16000;
  spec.height = 1;
  const std::string path = write_test_png(dir / "bomb.png", spec);
  std::string bytes = test::file_bytes(path);
  // IHDR's height is at bytes 20..23 (after the signature, the chunk's length and type): set
  // it to 16000 and give the chunk its new CRC (over type and data, bytes 12..28).
  bytes[20] = 0, bytes[21] = 0, bytes[22] = 0x3e, bytes[23] = static_cast<char>(0x80);
  std::uint32_t crc = 0xffffffffu;
  for (int i = 12; i < 29; ++i) {
    crc ^= static_cast<std::uint8_t>(bytes[i]);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  crc ^= 0xffffffffu;
  for (int k = 0; k < 4; ++k) bytes[29 + k] = static_cast<char>(crc >> (24 - 8 * k));
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    read_image(path);
    FAIL() << "the header was believed";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bomb.png"), std::string::npos) << m;
    EXPECT_NE(m.find("can hold"), std::string::npos) << m;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace framefield
