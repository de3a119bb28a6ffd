// InterpolationOptions::validate() and DeformedCrossOptions::validate(): the options of the
// field stages, checked in one place.
#include "framefield/core/detail/option_checks.h"
#include "framefield/field/deformed_cross_field.h"
#include "framefield/field/frame_field_interpolation.h"

namespace framefield {

void InterpolationOptions::validate() const {
  detail::require_enum("InterpolationOptions", "weights", weights, 2);
}

void DeformedCrossOptions::validate() const {
  detail::require_enum("DeformedCrossOptions", "weights", weights, 2);
}

}  // namespace framefield
