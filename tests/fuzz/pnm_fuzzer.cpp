// The binary PGM/PPM reader (imageio/pnm_io.h) on arbitrary bytes.

#include <cstdint>

#include "framefield/core/error.h"
#include "framefield/imageio/pnm_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = framefield::fuzz::input_file(".ppm", data, size);
  try {
    framefield::read_pnm(path);
  } catch (const framefield::Error&) {
  }
  return 0;
}
