// framequad's pictures go through the image codecs: --hatch x.jpg writes JPEG (never PNG
// bytes under another name), and a name without a picture format is refused before work.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app_runner.h"

namespace fs = std::filesystem;

using namespace framefield::test;  // run_app, unique_name, Outcome

namespace {

const std::string kMesh = std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes/decimated_knight.off";

std::string first_bytes(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  return s.substr(0, static_cast<std::size_t>(in.gcount()));
}

}  // namespace

TEST(FramequadOutputs, HatchPicturesAreWrittenInTheFormatTheirNameAsksFor) {
  const std::string jpg = unique_name("knight.jpg"), tif = unique_name("knight.tif");
  const std::string jpg_deformed = unique_name("knight_deformed.jpg");
  Outcome r = run_app("framequad", kMesh + " --curvature --field-only --size 120 --hatch " + jpg);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(first_bytes(jpg, 3), "\xff\xd8\xff");
  EXPECT_EQ(first_bytes(jpg_deformed, 3), "\xff\xd8\xff");
  r = run_app("framequad", kMesh + " --curvature --field-only --size 120 --hatch " + tif);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string tiff = first_bytes(tif, 2);
  EXPECT_TRUE(tiff == "II" || tiff == "MM") << "TIFF byte order mark";
}

TEST(FramequadOutputs, HatchWithoutAPictureFormatIsRefused) {
  for (const std::string& name : {unique_name("noextension"), unique_name("x.unknownformat")}) {
    const Outcome r =
        run_app("framequad", kMesh + " --curvature --field-only --size 120 --hatch " + name);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--hatch"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(name));
  }
}
