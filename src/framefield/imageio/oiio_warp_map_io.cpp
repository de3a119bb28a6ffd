// Warp maps as 2-channel 32-bit float OpenEXR files (part of the OpenImageIO plugin, see
// oiio_codec.h).

#include "framefield/imageio/oiio_codec.h"

#include <OpenImageIO/imageio.h>

#include <cctype>
#include <climits>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/core/storage.h"
#include "framefield/core/warp_map.h"

namespace framefield {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSourceWidth = "framefield:source_width";
constexpr const char* kSourceHeight = "framefield:source_height";

bool has_exr_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".exr";
}

}  // namespace

void oiio_write_warp_map(const std::string& path, const WarpMap& map) {
  const std::optional<std::size_t> floats = checked_product({map.width, map.height, 2});
  if (map.width <= 0 || map.height <= 0 || !floats || map.xy.size() != *floats) {
    throw InvalidInput("write_warp_map: map of " + std::to_string(map.width) + " x " +
                       std::to_string(map.height) + " pixels holds " +
                       std::to_string(map.xy.size()) + " floats (writing '" + path + "')");
  }
  if (map.width > INT_MAX || map.height > INT_MAX || map.source_width <= 0 ||
      map.source_height <= 0 || map.source_width > INT_MAX || map.source_height > INT_MAX) {
    throw InvalidInput("write_warp_map: map or source size out of range (writing '" + path + "')");
  }
  const fs::path target(path);
  if (!has_exr_extension(target)) {
    throw IoError("'" + path + "': a warp map is written as OpenEXR, the name must end in .exr");
  }
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw IoError("cannot write '" + path + "': no EXR writer: " + OIIO::geterror());
  OIIO::ImageSpec spec(static_cast<int>(map.width), static_cast<int>(map.height), 2,
                       OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"x", "y"};
  spec.alpha_channel = -1;
  spec.attribute("compression", "zip");
  spec.attribute(kSourceWidth, static_cast<int>(map.source_width));
  spec.attribute(kSourceHeight, static_cast<int>(map.source_height));

  StagedFile staged(path);
  auto fail = [&](const std::string& why) {
    out.reset();  // closes the temporary file; ~StagedFile removes it
    throw IoError("cannot write '" + path + "': " + why);
  };
  if (!out->open(staged.path(), spec)) fail(out->geterror());
  if (!out->write_image(OIIO::TypeDesc::FLOAT, map.xy.data())) fail(out->geterror());
  if (!out->close()) fail(out->geterror());
  out.reset();
  staged.commit();
}

WarpMap oiio_read_warp_map(const std::string& path, const ImageReadOptions& options) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw IoError("cannot read the warp map '" + path + "': " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  int cx = -1, cy = -1;
  for (int c = 0; c < spec.nchannels; ++c) {
    const std::string& name = spec.channel_name(c);
    if (name == "x") cx = c;
    if (name == "y") cy = c;
  }
  if (cx < 0 || cy < 0) {
    throw IoError("'" + path + "' has no \"x\" and \"y\" channels (not a warp map)");
  }
  const int sw = spec.get_int_attribute(kSourceWidth, -1);
  const int sh = spec.get_int_attribute(kSourceHeight, -1);
  if (sw <= 0 || sh <= 0) {
    throw IoError("'" + path + "' lacks the attributes " + kSourceWidth + " and " + kSourceHeight +
                  " (not a warp map)");
  }
  if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1) {
    throw IoError("'" + path + "' is not a 2D map");
  }
  // The map's size is the output's; the source size it records is checked against the image
  // it is applied to (apply_warp_map), which was read under the same limit.
  check_pixel_limit(path, spec.width, spec.height, options);
  const int nc = spec.nchannels;
  const std::optional<std::size_t> all_floats = checked_product({spec.width, spec.height, nc});
  if (!all_floats) throw IoError("'" + path + "': the map's size overflows");
  std::vector<float> all(*all_floats);
  const bool decoded = in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, all.data());
  const std::string damage = in->geterror();
  if (!decoded || !damage.empty()) {
    throw IoError("'" + path + "' is damaged or truncated: " +
                  (damage.empty() ? std::string("the decoder failed") : damage));
  }
  WarpMap map;
  map.width = spec.width;
  map.height = spec.height;
  map.source_width = sw;
  map.source_height = sh;
  if (nc == 2 && cx == 0 && cy == 1) {
    map.xy = std::move(all);
  } else {
    map.xy.resize(checked_product({map.width, map.height, 2}).value());
    for (std::size_t p = 0; p < map.xy.size() / 2; ++p) {
      map.xy[2 * p] = all[p * nc + cx];
      map.xy[2 * p + 1] = all[p * nc + cy];
    }
  }
  return map;
}

}  // namespace framefield
