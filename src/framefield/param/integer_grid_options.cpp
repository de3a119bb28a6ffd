// IntegerGridOptions::validate() and UntangleOptions::validate(): the parametrisation's
// options, checked in one place.
#include "framefield/core/detail/option_checks.h"
#include "framefield/param/integer_grid_map.h"
#include "framefield/param/uv_untangle.h"

namespace framefield {

void IntegerGridOptions::validate() const {
  using namespace detail;
  constexpr const char* kOwner = "IntegerGridOptions";
  require_int_in(kOwner, "stiffening_rounds", stiffening_rounds, 0, 100);
  require_above_at_most(kOwner, "stiffening_threshold", stiffening_threshold, 0.0, 1e6);
  require_in(kOwner, "singular_fan_weight", singular_fan_weight, 1.0, 1e6);
  require_in(kOwner, "cancel_distance", cancel_distance, 0.0, 100.0);
  require_in(kOwner, "merge_distance", merge_distance, 0.0, 100.0);
}

void UntangleOptions::validate() const {
  using namespace detail;
  constexpr const char* kOwner = "UntangleOptions";
  require_int_in(kOwner, "rings", rings, 1, 1024);
  require_int_in(kOwner, "max_rings", max_rings, rings, 1024);
  require_int_in(kOwner, "max_eps_steps", max_eps_steps, 1, 10000);
  require_int_in(kOwner, "sweeps", sweeps, 1, 10000);
  require_above_at_most(kOwner, "fit", fit, 0.0, 1e6);
  require_above_at_most(kOwner, "min_det", min_det, 0.0, 1.0);
}

}  // namespace framefield
