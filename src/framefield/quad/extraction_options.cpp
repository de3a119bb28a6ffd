// QuadExtractionOptions::validate(): the quad extraction's options, checked in one place.
#include <limits>

#include "framefield/core/detail/option_checks.h"
#include "framefield/quad/extract_quads.h"

namespace framefield {

void QuadExtractionOptions::validate() const {
  using namespace detail;
  constexpr const char* kOwner = "QuadExtractionOptions";
  require_between(kOwner, "seam_tolerance", seam_tolerance, 0.0, 0.25);
  require_in(kOwner, "boundary_corner_degrees", boundary_corner_degrees, 0.0, 180.0);
  require_int_in(kOwner, "max_grid_points", max_grid_points, 1,
                 std::numeric_limits<long long>::max());
}

}  // namespace framefield
