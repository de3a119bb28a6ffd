// validate() of the 2D pipeline's options (triangulation, resampling, the whole warp, the
// live warp):
// their ranges, checked in one place.
#include "framefield/core/detail/option_checks.h"
#include "framefield/warp2d/frame_warp.h"
#include "framefield/warp2d/live_warp.h"
#include "framefield/warp2d/resample.h"
#include "framefield/warp2d/triangulate.h"

namespace framefield {

void TriangulateOptions::validate() const {
  constexpr const char* kOwner = "TriangulateOptions";
  detail::require_int_in(kOwner, "target_triangles", target_triangles, 0, 5000000);
  // CGAL's refinement terminates for shape bounds up to B = 0.125 (20.7 degrees).
  detail::require_in(kOwner, "min_angle_deg", min_angle_deg, 0.0, 20.7);
}

void ResampleOptions::validate() const {
  constexpr const char* kOwner = "ResampleOptions";
  detail::require_enum(kOwner, "interpolation", interpolation, 4);
  detail::require_int_in(kOwner, "threads", threads, 0, 1024);
}

void WarpOptions::validate() const {
  constexpr const char* kOwner = "WarpOptions";
  detail::validate_member(kOwner, "triangulate", [&] { triangulate.validate(); });
  detail::validate_member(kOwner, "interpolation", [&] { interpolation.validate(); });
  detail::validate_member(kOwner, "deform", [&] { deform.validate(); });
  detail::validate_member(kOwner, "resample", [&] { resample.validate(); });
  detail::require_enum(kOwner, "canvas", canvas, 2);
}

void LiveWarpOptions::validate() const {
  constexpr const char* kOwner = "LiveWarpOptions";
  detail::validate_member(kOwner, "warp", [&] { warp.validate(); });
  detail::require_int_in(kOwner, "preview_iterations", preview_iterations, 1, 1000000);
  detail::require_int_in(kOwner, "drag_iterations", drag_iterations, 0, 1000000);
}

}  // namespace framefield
