// Surface constraint files on a 4 x 4 grid (32 faces): the reference text format
// (FUZZ_TEXT=1) or the JSON form (FUZZ_TEXT=0), with its constraint quads.

#include <cstdint>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/primitives.h"
#include "framefield/field/constraint_sources.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const framefield::TriMesh mesh = framefield::make_grid(4, 4);
  try {
#if FUZZ_TEXT
    const std::string path = framefield::fuzz::input_file(".txt", data, size);
    framefield::read_face_constraints_text(path, mesh);
#else
    const std::string text(reinterpret_cast<const char*>(data), size);
    framefield::parse_face_constraints_json(text, mesh, "fuzz.json");
#endif
  } catch (const framefield::Error&) {
  }
  return 0;
}
