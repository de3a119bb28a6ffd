// Hostile and damaged image files: sizes that wrap around 2^64, headers that claim more
// than the file holds, images above the pixel limit, bad PNM maxvals, truncated JPEG and
// PNG. Each is refused with the file's name and the reason, before any pixel memory is
// allocated where the header alone tells.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/image.h"
#include "framefield/core/storage.h"
#include "framefield/imageio/image_io.h"
#include "test_files.h"

using namespace framefield;
using namespace framefield::test;  // scratch_folder, file_bytes, write_bytes
namespace fs = std::filesystem;

namespace {

/// The message of the IoError that reading `path` throws ("" if it does not throw one).
std::string read_error(const std::string& path, const ImageReadOptions& options = {}) {
  try {
    read_image(path, options);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

void expect_contains(const std::string& message, std::initializer_list<std::string> parts) {
  ASSERT_FALSE(message.empty()) << "no IoError";
  for (const std::string& p : parts) EXPECT_NE(message.find(p), std::string::npos) << message;
}

std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t c = 0xffffffffu;
  for (const unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

std::string be32(std::uint32_t v) {
  return {char(v >> 24), char((v >> 16) & 0xff), char((v >> 8) & 0xff), char(v & 0xff)};
}

std::string png_chunk(const std::string& type, const std::string& data) {
  return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(crc32(type + data));
}

/// A PNG file whose header says width x height RGB (8-bit), with a few bytes of pixel data.
std::string png_claiming(std::uint32_t width, std::uint32_t height) {
  const std::string ihdr = be32(width) + be32(height) + std::string("\x08\x02\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) +
         png_chunk("IDAT", std::string("\x78\x9c\x63\x00\x00\x00\x01\x00\x01", 9)) +
         png_chunk("IEND", "");
}

/// Runs `f` in a child process whose address space is limited to 1 GiB and expects it to
/// exit with 0: a reader that allocated what a hostile header claims would fail there with
/// std::bad_alloc instead of the clear error `f` checks for.
template <class F>
[[noreturn]] void exit_within_one_gib(F& f) {
#if !defined(__SANITIZE_ADDRESS__)  // AddressSanitizer's shadow memory needs more than 1 GiB
  const rlimit limit{rlim_t{1} << 30, rlim_t{1} << 30};
  setrlimit(RLIMIT_AS, &limit);
#endif
  std::exit(f() ? 0 : 1);
}
template <class F>
void expect_within_one_gib(F f) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(exit_within_one_gib(f), ::testing::ExitedWithCode(0), "");
}

}  // namespace

TEST(CheckedProduct, RefusesOverflowAndNegativeFactors) {
  EXPECT_EQ(checked_product({}).value(), 1u);
  EXPECT_EQ(checked_product({3, 4, 5}).value(), 60u);
  EXPECT_EQ(checked_product({7, 0, 9}).value(), 0u);
  EXPECT_FALSE(checked_product({-1, 4}));
  EXPECT_FALSE(checked_product({2147380029, 1431724848, 6}));  // wraps to 11936 bytes
  EXPECT_FALSE(checked_product({std::int64_t{1} << 32, std::int64_t{1} << 32}));  // wraps to 0
  const std::int64_t max = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(checked_product({max}).value(), static_cast<std::size_t>(max));
  EXPECT_FALSE(checked_product({max, 2}));
  EXPECT_FALSE(checked_product({std::int64_t{1} << 62, 2}));  // 2^63 > PTRDIFF_MAX
  EXPECT_FALSE(image_bytes(std::int64_t{1} << 31, std::int64_t{1} << 31, 4, PixelType::f32));
  EXPECT_EQ(image_bytes(3, 2, 4, PixelType::u16).value(), 48u);
}

TEST(ImageLimits, AnImageWhoseSizeOverflowsCannotBeMade) {
  EXPECT_THROW(Image(std::int64_t{1} << 31, std::int64_t{1} << 31, 4, PixelType::f32),
               InvalidInput);
  EXPECT_THROW(Image(-1, 4, 3, PixelType::u8), InvalidInput);
}

TEST(ImageLimits, PpmSizesThatWrapAroundAreRefused) {
  const fs::path dir = scratch_folder();
  // width x height x 6 wraps around 2^64 to 11936 bytes, which the file holds.
  const std::string wrap = write_bytes(
      dir / "wrap.ppm", "P6\n2147380029 1431724848\n65535\n" + std::string(11936, '\x7f'));
  expect_contains(read_error(wrap), {"wrap.ppm", "2147380029 x 1431724848", "too large"});
  ImageReadOptions no_limit;
  no_limit.max_pixels = std::numeric_limits<std::int64_t>::max();
  expect_contains(read_error(wrap, no_limit), {"wrap.ppm", "too large", "overflows"});
  // 2^32 x 2^32 wraps to 0 bytes: an empty file body must not pass either.
  const std::string zero = write_bytes(dir / "zero.ppm", "P6\n4294967296 4294967296\n255\n");
  expect_contains(read_error(zero), {"zero.ppm", "too large"});
  expect_contains(read_error(zero, no_limit), {"zero.ppm", "too large", "overflows"});
  fs::remove_all(dir);
}

TEST(ImageLimits, HugePpmHeaderIsTooLargeWithTheFileName) {
  const fs::path dir = scratch_folder();
  const std::string big = write_bytes(dir / "big.ppm", "P6\n99999999 99999999\n255\n");
  expect_contains(read_error(big), {"big.ppm", "99999999 x 99999999", "too large", "268435456"});
  ImageReadOptions hinted;
  hinted.max_pixels_hint = "--max-pixels";
  expect_contains(read_error(big, hinted), {"--max-pixels raises it"});
  fs::remove_all(dir);
}

TEST(ImageLimits, PpmHeaderClaimingMoreThanTheFileIsTruncatedBeforeAllocating) {
  const fs::path dir = scratch_folder();
  const std::string claim = write_bytes(dir / "claim.ppm", "P6\n40000 40000\n255\nabc");
  // Under the default limit it is too large; with the limit raised, the file size is checked
  // before the 4.8 GB the header asks for are allocated.
  expect_contains(read_error(claim), {"claim.ppm", "too large"});
  ImageReadOptions raised;
  raised.max_pixels = 2000000000;
  expect_contains(read_error(claim, raised),
                  {"claim.ppm", "truncated", "4800000000 bytes", "holds 3"});
  expect_within_one_gib(
      [&] { return read_error(claim, raised).find("truncated") != std::string::npos; });
  fs::remove_all(dir);
}

TEST(ImageLimits, PngHeaderAboveTheLimitIsRefusedBeforeAllocating) {
  const fs::path dir = scratch_folder();
  const std::string bomb = write_bytes(dir / "bomb.png", png_claiming(100000, 100000));
  expect_contains(read_error(bomb), {"bomb.png", "100000 x 100000", "too large"});
  expect_within_one_gib([&] { return read_error(bomb).find("too large") != std::string::npos; });
  fs::remove_all(dir);
}

TEST(ImageLimits, TheLimitIsExactAndAppliesToEveryFormatAndToWarpMaps) {
  const fs::path dir = scratch_folder();
  const Image im(100, 50, 3, PixelType::u8);
  for (const char* name : {"a.png", "a.ppm", "a.tif", "a.jpg"}) {
    const std::string path = (dir / name).string();
    write_image(path, im);
    ImageReadOptions limit;
    limit.max_pixels = 5000;
    EXPECT_EQ(read_image(path, limit).width, 100) << name;
    limit.max_pixels = 4999;
    expect_contains(read_error(path, limit), {name, "100 x 50", "too large", "4999"});
  }
  WarpMap map;
  map.width = 20;
  map.height = 10;
  map.source_width = 100;
  map.source_height = 50;
  map.xy.assign(400, 1.5f);
  const std::string map_path = (dir / "map.exr").string();
  write_warp_map(map_path, map);
  ImageReadOptions limit;
  limit.max_pixels = 200;
  EXPECT_EQ(read_warp_map(map_path, limit).width, 20);
  limit.max_pixels = 199;
  try {
    read_warp_map(map_path, limit);
    FAIL() << "a map above the limit was read";
  } catch (const IoError& e) {
    expect_contains(e.what(), {"map.exr", "20 x 10", "too large"});
  }
  fs::remove_all(dir);
}

TEST(ImageLimits, PnmMaxvalIsCheckedAndOtherMaxvalsAreScaled) {
  const fs::path dir = scratch_folder();
  const std::string big = write_bytes(dir / "maxval.ppm", "P6\n1 1\n65536\n" + std::string(6, 'x'));
  expect_contains(read_error(big), {"maxval.ppm", "maxval 65536", "1 to 65535"});
  const std::string zero = write_bytes(dir / "zero.pgm", "P5\n1 1\n0\n" + std::string(1, '\0'));
  expect_contains(read_error(zero), {"zero.pgm", "maxval 0"});
  // maxval 15: one byte per sample, scaled to 0..255.
  const std::string four_bit =
      write_bytes(dir / "four.pgm", std::string("P5\n3 1\n15\n") + char(0) + char(15) + char(5));
  const Image a = read_image(four_bit);
  ASSERT_EQ(a.type, PixelType::u8);
  EXPECT_EQ(a.data, (std::vector<std::uint8_t>{0, 255, 85}));
  // maxval 1000: two bytes per sample (big-endian), scaled to 0..65535.
  const std::string ten_bit =
      write_bytes(dir / "ten.pgm", std::string("P5\n2 1\n1000\n") + char(0x03) + char(0xe8) +
                                       char(0x01) + char(0xf4));
  const Image b = read_image(ten_bit);
  ASSERT_EQ(b.type, PixelType::u16);
  EXPECT_EQ(b.pixels<std::uint16_t>()[0], 65535);
  EXPECT_EQ(b.pixels<std::uint16_t>()[1], 32768);  // 500 / 1000, rounded
  // A sample above maxval is named with its pixel.
  const std::string above = write_bytes(
      dir / "above.pgm", std::string("P5\n2 2\n100\n") + char(1) + char(2) + char(3) + char(101));
  expect_contains(read_error(above), {"above.pgm", "sample 101", "pixel (1, 1)", "maxval 100"});
  fs::remove_all(dir);
}

TEST(ImageLimits, MalformedPnmHeadersSayWhatIsWrong) {
  const fs::path dir = scratch_folder();
  expect_contains(read_error(write_bytes(dir / "w.ppm", "P6\nx 4\n255\n")),
                  {"w.ppm", "width is not a number"});
  expect_contains(read_error(write_bytes(dir / "h.ppm", "P6\n4 ")), {"h.ppm", "before the height"});
  expect_contains(read_error(write_bytes(dir / "z.ppm", "P6\n0 4\n255\n")),
                  {"z.ppm", "size is 0 x 4"});
  expect_contains(read_error(write_bytes(dir / "d.ppm", "P6\n4 99999999999999999999\n255\n")),
                  {"d.ppm", "height has too many digits"});
  fs::remove_all(dir);
}

TEST(ImageLimits, TruncatedJpegAndPngAreErrorsNamingTheFile) {
  const fs::path dir = scratch_folder();
  for (const char* name : {"rocket.jpg", "coffee.png"}) {
    const std::string photo = std::string(FRAMEFIELD_SOURCE_DIR) + "/images/" + name;
    const std::string whole = file_bytes(photo);
    ASSERT_GT(whole.size(), 10000u);
    const std::string cut =
        write_bytes(dir / (std::string("cut_") + name), whole.substr(0, whole.size() / 2));
    expect_contains(read_error(cut), {std::string("cut_") + name, "truncated"});
    EXPECT_GT(read_image(photo).width, 0) << "the whole file reads";
  }
  fs::remove_all(dir);
}

