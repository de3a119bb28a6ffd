// Reading and writing image and map files: binary PNM directly (pnm_io.h), every
// other format through the OpenImageIO plugin, loaded on first use (oiio_codec.h).

#include "framefield/imageio/image_io.h"

#include <dlfcn.h>

#include <cctype>

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/imageio/jpeg_io.h"
#include "framefield/imageio/oiio_codec.h"
#include "framefield/imageio/png_io.h"
#include "framefield/imageio/pnm_io.h"
#include "framefield/core/warp_map.h"

namespace framefield {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPluginName = "libframefield_oiio.so";

/// Where the plugin may be: beside the program, in ../lib from it, and in the build
/// tree's output folder (for tests and programs run from the build tree).
std::vector<fs::path> plugin_candidates() {
  std::vector<fs::path> dirs;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path());
    dirs.push_back(exe.parent_path().parent_path() / "lib");
  }
#ifdef FRAMEFIELD_PLUGIN_DIR
  dirs.emplace_back(FRAMEFIELD_PLUGIN_DIR);
#endif
  std::vector<fs::path> files;
  for (const fs::path& d : dirs) files.push_back(d / kPluginName);
  return files;
}

/// The plugin's entry table, loaded once. \throw IoError naming `path` (the file that
/// needed it) when no plugin can be loaded.
const OiioCodec& codec(const std::string& path) {
  static std::mutex mutex;
  static const OiioCodec* loaded = nullptr;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded) return *loaded;
  std::string tried;
  for (const fs::path& file : plugin_candidates()) {
    void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      tried += (tried.empty() ? "" : "; ") + std::string(dlerror());
      continue;
    }
    using Entry = const OiioCodec* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, "framefield_oiio_codec"));
    const OiioCodec* table = entry ? entry() : nullptr;
    if (table && table->version == OiioCodec::kVersion) {
      loaded = table;
      return *loaded;
    }
    dlclose(handle);
    tried += (tried.empty() ? "" : "; ") + file.string() + ": not a matching framefield plugin";
  }
  throw IoError("'" + path + "': the image format needs " + kPluginName +
                ", which could not be loaded (" + tried + ")");
}

/// Rethrows a plugin status as the framefield error it stands for.
void raise(CodecStatus status, const std::string& message) {
  switch (status) {
    case CodecStatus::ok:
      return;
    case CodecStatus::invalid_input:
      throw InvalidInput(message);
    default:
      throw IoError(message);
  }
}

/// The extension of `path`'s file name, lower case, without the dot ("" if none).
std::string lower_extension(const std::string& path) {
  const std::string name = fs::path(path).filename().string();
  const auto dot = name.find_last_of('.');
  if (dot == std::string::npos || dot == 0) return "";
  std::string ext = name.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void check_exists(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError("'" + path + "' does not exist");
  if (fs::is_directory(path, ec)) throw IoError("'" + path + "' is a folder, not a file");
}

}  // namespace

Image read_image(const std::string& path, const ImageReadOptions& options) {
  options.validate();
  check_exists(path);
  if (is_pnm_path(path))
    if (std::optional<Image> pnm = read_pnm(path, options)) return std::move(*pnm);
  if (options.builtin_codecs && is_png_path(path))
    if (std::optional<Image> png = read_png(path, options)) return std::move(*png);
  if (options.builtin_codecs && is_jpeg_path(path))
    if (std::optional<Image> jpeg = read_jpeg(path, options)) return std::move(*jpeg);
  Image image;
  std::string error;
  raise(codec(path).read_image(path, options, image, error), error);
  return image;
}

void write_image(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.channels < 1 || image.channels > 4) {
    throw InvalidInput("write_image: cannot write a " + std::to_string(image.width) + " x " +
                       std::to_string(image.height) + " image with " +
                       std::to_string(image.channels) + " channels to '" + path + "'");
  }
  const std::optional<std::size_t> bytes =
      image_bytes(image.width, image.height, image.channels, image.type);
  if (!bytes || image.data.size() != *bytes) {
    throw InvalidInput("write_image: image data holds " + std::to_string(image.data.size()) +
                       " bytes, expected " + (bytes ? std::to_string(*bytes) : "more") +
                       " (writing '" + path + "')");
  }
  if (is_pnm_path(path) && write_pnm(path, image)) return;
  if (is_png_path(path) && write_png(path, image)) return;
  if (is_jpeg_path(path) && write_jpeg(path, image)) return;
  std::string error;
  raise(codec(path).write_image(path, image, error), error);
}

void check_image_format(const std::string& path) {
  if (lower_extension(path).empty())
    throw IoError("'" + path + "' has no extension to choose an image format by (e.g. .png)");
  if (is_pnm_path(path) || is_png_path(path) || is_jpeg_path(path)) return;
  std::string error;
  raise(codec(path).check_image_format(path, error), error);
}

void check_warp_map_format(const std::string& path) {
  if (lower_extension(path) != "exr")
    throw IoError("'" + path + "': a warp map is written as OpenEXR, the name must end in .exr");
}

WarpMap read_warp_map(const std::string& path, const ImageReadOptions& options) {
  options.validate();
  check_exists(path);
  WarpMap map;
  std::string error;
  raise(codec(path).read_warp_map(path, options, map, error), error);
  return map;
}

void write_warp_map(const std::string& path, const WarpMap& map) {
  check_warp_map_format(path);
  std::string error;
  raise(codec(path).write_warp_map(path, map, error), error);
}

}  // namespace framefield
