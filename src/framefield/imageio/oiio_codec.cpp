// Entry table of the OpenImageIO plugin (see oiio_codec.h).

#include "framefield/imageio/oiio_codec.h"

#include <exception>

#include "framefield/core/error.h"

namespace framefield {
namespace {

/// Runs `f`, turning the framefield error it throws into a status and a message.
template <class F>
CodecStatus guarded(std::string& error, F&& f) {
  try {
    f();
    return CodecStatus::ok;
  } catch (const IoError& e) {
    error = e.what();
    return CodecStatus::io_error;
  } catch (const InvalidInput& e) {
    error = e.what();
    return CodecStatus::invalid_input;
  } catch (const std::exception& e) {
    error = e.what();
    return CodecStatus::other;
  }
}

const OiioCodec kCodec = {
    OiioCodec::kVersion,
    [](const std::string& path, const ImageReadOptions& options, Image& out, std::string& error) {
      return guarded(error, [&] { out = oiio_read_image(path, options); });
    },
    [](const std::string& path, const Image& image, std::string& error) {
      return guarded(error, [&] { oiio_write_image(path, image); });
    },
    [](const std::string& path, std::string& error) {
      return guarded(error, [&] { oiio_check_image_format(path); });
    },
    [](const std::string& path, const ImageReadOptions& options, WarpMap& out, std::string& error) {
      return guarded(error, [&] { out = oiio_read_warp_map(path, options); });
    },
    [](const std::string& path, const WarpMap& map, std::string& error) {
      return guarded(error, [&] { oiio_write_warp_map(path, map); });
    },
};

}  // namespace
}  // namespace framefield

extern "C" __attribute__((visibility("default"))) const framefield::OiioCodec*
framefield_oiio_codec() {
  return &framefield::kCodec;
}
