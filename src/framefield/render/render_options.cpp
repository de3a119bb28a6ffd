// The validate() of the render options (HatchOptions, HatchRenderOptions,
// StrokeTextureOptions): their ranges, checked in one place.
#include <cmath>

#include "framefield/core/detail/option_checks.h"
#include "framefield/render/hatch.h"
#include "framefield/render/hatch_render.h"
#include "framefield/render/stroke_texture.h"

namespace framefield {

void HatchOptions::validate() const {
  using namespace detail;
  constexpr const char* kOwner = "HatchOptions";
  require_above(kOwner, "spacing", spacing, 0.0);
  require_above_at_most(kOwner, "fine_ratio", fine_ratio, 0.0, 1.0);
  require_above(kOwner, "thick_width", thick_width, 0.0);
  require_above(kOwner, "thin_width", thin_width, 0.0);
  require_enum(kOwner, "style", style, 2);
  require_above_at_most(kOwner, "stroke_length", stroke_length, 0.0, 8.0);
  require_int_in(kOwner, "threads", threads, 0);
}

void HatchRenderOptions::validate() const {
  using namespace detail;
  constexpr const char* kOwner = "HatchRenderOptions";
  require_int_in(kOwner, "width", width, 16, 16384);
  require_finite(kOwner, "yaw_deg", yaw_deg);
  require_between(kOwner, "pitch_deg", pitch_deg, -90.0, 90.0);
  require_at_least(kOwner, "distance", distance, 0.0);
  require_in(kOwner, "fov_deg", fov_deg, 1.0, 120.0);
  require_in(kOwner, "margin", margin, 0.0, 0.4);
  require_int_in(kOwner, "supersampling", supersampling, 1, 8);
  const double norm = std::hypot(light[0], light[1], light[2]);
  if (!(std::isfinite(norm) && norm > 0.0))
    throw InvalidOption(kOwner, "light", "must be finite and non-zero",
                        "(" + option_value(light[0]) + ", " + option_value(light[1]) + ", " +
                            option_value(light[2]) + ")");
  require_in(kOwner, "ambient", ambient, 0.0, 1.0);
  validate_member(kOwner, "hatch", [&] { hatch.validate(); });
}

void StrokeTextureOptions::validate() const {
  using namespace detail;
  constexpr const char* kOwner = "StrokeTextureOptions";
  require_int_in(kOwner, "tile", tile, 1, 256);
  require_above_at_most(kOwner, "length", length, 0.0, tile);
  require_at_least_below(kOwner, "length_jitter", length_jitter, 0.0, 1.0);
  require_in(kOwner, "angle_jitter_deg", angle_jitter_deg, 0.0, 45.0);
  require_int_in(kOwner, "max_failures", max_failures, 1);
}

}  // namespace framefield
