// The validate() of the constraint sources' options (CurvatureConstraintOptions,
// QuadConstraintOptions): their ranges, checked in one place.
#include <cmath>

#include "framefield/core/detail/option_checks.h"
#include "framefield/field/constraint_sources.h"
#include "framefield/field/curvature_field.h"

namespace framefield {

void CurvatureConstraintOptions::validate() const {
  using namespace detail;
  constexpr const char* kOwner = "CurvatureConstraintOptions";
  require_in(kOwner, "anisotropy", anisotropy, 0.0, 1.0);
  require_at_least(kOwner, "min_curvature", min_curvature, 0.0);
  require_above(kOwner, "min_length", min_length, 0.0);
  if (!(std::isfinite(max_length) && max_length >= min_length))
    throw InvalidOption(kOwner, "max_length",
                        "must be finite and >= min_length (" + option_value(min_length) + ")",
                        option_value(max_length));
  require_int_in(kOwner, "smoothing", smoothing, 0);
  require_above_at_most(kOwner, "curvature_radius", curvature_radius, 0.0, 1.0);
  require_above_at_most(kOwner, "alignment_length", alignment_length, 0.0, 1.0);
  require_above(kOwner, "confident_anisotropy", confident_anisotropy, 0.0);
}

void QuadConstraintOptions::validate() const {
  using namespace detail;
  constexpr const char* kOwner = "QuadConstraintOptions";
  require_above(kOwner, "max_distance", max_distance, 0.0);
  require_at_least_below(kOwner, "min_normal_dot", min_normal_dot, -1.0, 1.0);
}

}  // namespace framefield
