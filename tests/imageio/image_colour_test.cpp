// What photo users expect from the readers and writers: the EXIF orientation applied,
// the ICC profile carried, and 8-bit data written to OpenEXR as linear light.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "framefield/core/image.h"
#include "framefield/imageio/image_io.h"
#include "test_files.h"

using namespace framefield;
using namespace framefield::test;  // scratch_folder, file_bytes, write_bytes
namespace fs = std::filesystem;

namespace {

std::string data_file(const std::string& name) {
  return std::string(FRAMEFIELD_SOURCE_DIR) + "/tests/data/image/" + name;
}

void put_be32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (24 - 8 * k));
}

void put_text(std::vector<std::uint8_t>& b, std::size_t at, const std::string& text) {
  for (std::size_t k = 0; k < text.size(); ++k) b[at + k] = static_cast<std::uint8_t>(text[k]);
}

/// A small well-formed ICC v2 display profile (header, tag table, one 'cprt' text tag) for
/// the colour space "RGB " or "GRAY", with `note` in its text so that it can be found in a
/// file's bytes.
std::vector<std::uint8_t> icc_profile(const std::string& space, const std::string& note) {
  const std::string text = "framefield test profile " + note;
  const std::size_t tag_at = 128 + 4 + 12;
  const std::size_t tag_size = 8 + text.size() + 1;
  const std::size_t size = (tag_at + tag_size + 3) / 4 * 4;
  std::vector<std::uint8_t> p(size, 0);
  put_be32(p, 0, static_cast<std::uint32_t>(size));
  put_be32(p, 8, 0x02100000);  // version 2.1
  put_text(p, 12, "mntr");
  put_text(p, 16, space);
  put_text(p, 20, "XYZ ");
  put_text(p, 36, "acsp");
  put_be32(p, 68, 0x0000F6D6);  // the D50 illuminant, s15Fixed16
  put_be32(p, 72, 0x00010000);
  put_be32(p, 76, 0x0000D32D);
  put_be32(p, 128, 1);  // one tag
  put_text(p, 132, "cprt");
  put_be32(p, 136, static_cast<std::uint32_t>(tag_at));
  put_be32(p, 140, static_cast<std::uint32_t>(tag_size));
  put_text(p, tag_at, "text");
  put_text(p, tag_at + 8, text);
  return p;
}

/// A gradient image.
Image gradient(std::int64_t w, std::int64_t h, int channels) {
  Image im(w, h, channels, PixelType::u8);
  for (std::size_t k = 0; k < im.data.size(); ++k) im.data[k] = static_cast<std::uint8_t>(k * 7);
  return im;
}

double srgb_to_linear(double v) {
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

}  // namespace

TEST(ImageColour, EveryExifOrientationIsApplied) {
  // orientation_<n>.tif stores the 5 x 3 picture D(u, v) = 10 + 20 u + 80 v turned as tag n
  // says (make_orientation_images.sh); read, it must be D again.
  for (int n = 1; n <= 8; ++n) {
    SCOPED_TRACE("orientation " + std::to_string(n));
    const Image im = read_image(data_file("orientation_" + std::to_string(n) + ".tif"));
    ASSERT_EQ(im.width, 5);
    ASSERT_EQ(im.height, 3);
    ASSERT_EQ(im.channels, 1);
    for (int v = 0; v < 3; ++v)
      for (int u = 0; u < 5; ++u)
        EXPECT_EQ(im.data[v * 5 + u], 10 + 20 * u + 80 * v) << "pixel (" << u << ", " << v << ")";
  }
}

TEST(ImageColour, PortraitJpegFromAPhoneIsTurnedUpright) {
  // Stored 16 x 32 with orientation 6; shown 32 x 16: red, green, blue, yellow on top,
  // cyan, magenta, white, black below (8 x 8 blocks).
  const Image im = read_image(data_file("orientation_6.jpg"));
  ASSERT_EQ(im.width, 32);
  ASSERT_EQ(im.height, 16);
  ASSERT_EQ(im.channels, 3);
  const int colours[8][3] = {{255, 0, 0},   {0, 255, 0},   {0, 0, 255},     {255, 255, 0},
                             {0, 255, 255}, {255, 0, 255}, {255, 255, 255}, {0, 0, 0}};
  for (int b = 0; b < 8; ++b) {
    const int u = (b % 4) * 8 + 4, v = (b / 4) * 8 + 4;
    const std::uint8_t* px = im.data.data() + (v * 32 + u) * 3;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(px[c], colours[b][c], 12) << "block " << b;
  }
}

TEST(ImageColour, IccProfileIsCarriedThroughPngJpegAndTiff) {
  const fs::path dir = scratch_folder();
  Image rgb = gradient(9, 5, 3);
  rgb.icc_profile = icc_profile("RGB ", "rgb");
  for (const char* name : {"p.png", "p.jpg", "p.tif"}) {
    const std::string path = (dir / name).string();
    write_image(path, rgb);
    EXPECT_EQ(read_image(path).icc_profile, rgb.icc_profile) << name;
  }
  // The profile is in the files (PNG compresses it into its iCCP chunk).
  EXPECT_NE(file_bytes((dir / "p.png").string()).find("iCCP"), std::string::npos);
  for (const char* name : {"p.jpg", "p.tif"})
    EXPECT_NE(file_bytes((dir / name).string()).find("framefield test profile rgb"),
              std::string::npos)
        << name;
  EXPECT_NE(file_bytes((dir / "p.jpg").string()).find("ICC_PROFILE"), std::string::npos);
  // RGBA into PNG keeps it; grey with a grey profile too.
  Image rgba = gradient(9, 5, 4);
  rgba.icc_profile = rgb.icc_profile;
  write_image((dir / "a.png").string(), rgba);
  EXPECT_EQ(read_image((dir / "a.png").string()).icc_profile, rgb.icc_profile);
  Image grey = gradient(9, 5, 1);
  grey.icc_profile = icc_profile("GRAY", "grey");
  write_image((dir / "g.png").string(), grey);
  EXPECT_EQ(read_image((dir / "g.png").string()).icc_profile, grey.icc_profile);
  fs::remove_all(dir);
}

TEST(ImageColour, AProfileThatDoesNotFitIsDroppedNotWritten) {
  const fs::path dir = scratch_folder();
  // A grey photo's profile on an RGB picture (e.g. a hatching drawn over it) would make the
  // file invalid: it is left out. OpenEXR holds linear values, so no display profile either.
  Image rgb = gradient(9, 5, 3);
  rgb.icc_profile = icc_profile("GRAY", "grey");
  write_image((dir / "x.png").string(), rgb);
  EXPECT_TRUE(read_image((dir / "x.png").string()).icc_profile.empty());
  rgb.icc_profile = icc_profile("RGB ", "rgb");
  write_image((dir / "x.exr").string(), rgb);
  EXPECT_EQ(file_bytes((dir / "x.exr").string()).find("framefield test profile"),
            std::string::npos);
  rgb.icc_profile.resize(40);  // not a profile at all
  write_image((dir / "y.png").string(), rgb);
  EXPECT_TRUE(read_image((dir / "y.png").string()).icc_profile.empty());
  fs::remove_all(dir);
}

TEST(ImageColour, ARealPhotoKeepsItsAdobeRgbProfile) {
  const Image photo = read_image(std::string(FRAMEFIELD_SOURCE_DIR) + "/images/rocket.jpg");
  ASSERT_EQ(photo.icc_profile.size(), 560u);
  const std::string bytes(photo.icc_profile.begin(), photo.icc_profile.end());
  EXPECT_EQ(bytes.substr(16, 4), "RGB ");
  EXPECT_EQ(bytes.substr(36, 4), "acsp");
  EXPECT_NE(bytes.find("Adobe RGB (1998)"), std::string::npos);
}

TEST(ImageColour, EightBitIntoExrIsLinearisedAndComesBackExactly) {
  const fs::path dir = scratch_folder();
  Image im(256, 1, 2, PixelType::u8);  // grey + alpha: every value, alpha 255 - value
  for (int v = 0; v < 256; ++v) {
    im.data[2 * v] = static_cast<std::uint8_t>(v);
    im.data[2 * v + 1] = static_cast<std::uint8_t>(v % 2 == 0 ? 255 : 128);
  }
  const std::string exr = (dir / "lin.exr").string();
  write_image(exr, im);
  const Image f = read_image(exr);
  ASSERT_EQ(f.type, PixelType::f32);
  ASSERT_EQ(f.channels, 2);
  for (int v = 0; v < 256; ++v) {
    EXPECT_NEAR(f.pixels<float>()[2 * v], srgb_to_linear(v / 255.0), 2e-6) << v;
    EXPECT_NEAR(f.pixels<float>()[2 * v + 1], v % 2 == 0 ? 1.0 : 128 / 255.0, 1e-6) << v;
  }
  // Linear float into PNG is encoded again: the 8-bit values come back (as 16-bit).
  const std::string png = (dir / "back.png").string();
  write_image(png, f);
  const Image back = read_image(png);
  ASSERT_EQ(back.type, PixelType::u16);
  int off = 0;
  for (int v = 0; v < 256; ++v)
    off += std::abs(int(back.pixels<std::uint16_t>()[2 * v]) - 257 * v) > 1;
  EXPECT_EQ(off, 0);
  // Float data is written to float formats as it is.
  write_image((dir / "f.tif").string(), f);
  EXPECT_EQ(read_image((dir / "f.tif").string()).data, f.data);
  fs::remove_all(dir);
}
