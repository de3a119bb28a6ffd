// Mesh readers (OBJ, OFF, PLY: FUZZ_EXTENSION picks one): read_mesh_data and read_mesh
// (parsing, polygon triangulation, validation, repairs) on arbitrary bytes.

#include <cstdint>

#include "framefield/core/error.h"
#include "framefield/core/mesh_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = framefield::fuzz::input_file(FUZZ_EXTENSION, data, size);
  try {
    framefield::read_mesh_data(path);
  } catch (const framefield::Error&) {
  }
  try {
    framefield::MeshReadOptions options;
    options.components = framefield::ComponentMode::keep_largest;
    framefield::MeshReport report;
    framefield::read_mesh(path, options, &report);
  } catch (const framefield::Error&) {
  }
  return 0;
}
