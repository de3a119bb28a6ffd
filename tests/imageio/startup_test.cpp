// A PNG or JPEG job reads and writes through the built-in codecs and never loads the
// OpenImageIO plugin (about 0.35 s of start-up). Its own executable: nothing else in the
// process may have loaded the plugin first.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "framefield/core/image.h"
#include "framefield/imageio/image_io.h"
#include "test_files.h"

namespace framefield {
namespace {

namespace fs = std::filesystem;

/// Whether the OpenImageIO plugin is mapped into this process.
bool plugin_loaded() {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find("libframefield_oiio") != std::string::npos) return true;
  return false;
}

TEST(BuiltinCodecs, APngOrJpegJobNeverLoadsThePlugin) {
  ASSERT_FALSE(plugin_loaded()) << "something loaded the plugin before the test";
  const fs::path dir = test::scratch_folder();
  const std::string root = FRAMEFIELD_SOURCE_DIR;
  const Image png = read_image(root + "/images/coffee.png");
  const Image jpg = read_image(root + "/images/rocket.jpg");
  write_image((dir / "a.png").string(), png);
  write_image((dir / "b.jpg").string(), jpg);
  check_image_format((dir / "c.png").string());
  EXPECT_FALSE(plugin_loaded());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace framefield
