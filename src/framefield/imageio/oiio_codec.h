#pragma once
/// \file oiio_codec.h
/// The OpenImageIO side of the imageio module, built as a plugin
/// (libframefield_oiio.so) that image_io.cpp loads on first use. OpenImageIO pulls in
/// some 250 shared libraries whose start-up costs about 0.35 s per process; loading it
/// only when a file needs it keeps `--help`, errors and PNM batch jobs fast.
/// Internal to the imageio module.

#include <string>

#include "framefield/core/image.h"
#include "framefield/imageio/image_io.h"
#include "framefield/core/warp_map.h"

namespace framefield {

// The implementations inside the plugin (they throw framefield errors).
Image oiio_read_image(const std::string& path, const ImageReadOptions& options);
void oiio_write_image(const std::string& path, const Image& image);
void oiio_check_image_format(const std::string& path);
WarpMap oiio_read_warp_map(const std::string& path, const ImageReadOptions& options);
void oiio_write_warp_map(const std::string& path, const WarpMap& map);

/// What a plugin call reports: no error, or the framefield error it would throw.
enum class CodecStatus { ok = 0, io_error = 1, invalid_input = 2, other = 3 };

/// The plugin's entry points. Errors do not cross the library boundary as
/// exceptions: each call returns its status and the message in `error`.
struct OiioCodec {
  static constexpr int kVersion = 2;
  int version = kVersion;
  CodecStatus (*read_image)(const std::string& path, const ImageReadOptions& options, Image& out,
                            std::string& error);
  CodecStatus (*write_image)(const std::string& path, const Image& image, std::string& error);
  CodecStatus (*check_image_format)(const std::string& path, std::string& error);
  CodecStatus (*read_warp_map)(const std::string& path, const ImageReadOptions& options,
                               WarpMap& out, std::string& error);
  CodecStatus (*write_warp_map)(const std::string& path, const WarpMap& map, std::string& error);
};

}  // namespace framefield

/// The symbol image_io.cpp looks up in the plugin.
extern "C" const framefield::OiioCodec* framefield_oiio_codec();
