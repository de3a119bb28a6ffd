// The image constraint file (warp2d/constraints.h): parse_constraints for a 640 x 480 image,
// then what every run does next with a parsed set: serialise it and build its outlines.

#include <cstdint>
#include <string>

#include "framefield/core/error.h"
#include "framefield/warp2d/constraints.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const framefield::ConstraintSet set =
        framefield::parse_constraints(text, "fuzz.json", 640.0, 480.0);
    framefield::constraints_to_json(set);
    framefield::constraint_outlines(set, 640.0, 480.0);
  } catch (const framefield::Error&) {
  }
  return 0;
}
