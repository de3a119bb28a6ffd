// InterpolationOptions::validate(): the interpolation's options, checked in one place.
#include "framefield/core/detail/option_checks.h"
#include "framefield/field/frame_field_interpolation.h"

namespace framefield {

void InterpolationOptions::validate() const {
  detail::require_enum("InterpolationOptions", "weights", weights, 2);
}

}  // namespace framefield
