// The warp-map reader (read_warp_map in imageio/image_io.h: an OpenEXR file read through the
// OpenImageIO plugin, which this process loads on first use) on arbitrary bytes.

#include <cstdint>

#include "framefield/core/error.h"
#include "framefield/warp2d/resample.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = framefield::fuzz::input_file(".exr", data, size);
  try {
    framefield::read_warp_map(path);
  } catch (const framefield::Error&) {
  }
  return 0;
}
