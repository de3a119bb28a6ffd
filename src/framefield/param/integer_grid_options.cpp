// IntegerGridOptions::validate(): the parametrisation's options, checked in one place.
#include "framefield/core/detail/option_checks.h"
#include "framefield/param/integer_grid_map.h"

namespace framefield {

void IntegerGridOptions::validate() const {
  using namespace detail;
  constexpr const char* kOwner = "IntegerGridOptions";
  require_int_in(kOwner, "stiffening_rounds", stiffening_rounds, 0, 100);
  require_above_at_most(kOwner, "stiffening_threshold", stiffening_threshold, 0.0, 1e6);
  require_in(kOwner, "singular_fan_weight", singular_fan_weight, 1.0, 1e6);
}

}  // namespace framefield
