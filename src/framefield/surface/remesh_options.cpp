// RemeshOptions::validate() and QuadMetricOptions::validate(): the quad stages' options,
// checked in one place.
#include <cmath>

#include "framefield/core/detail/option_checks.h"
#include "framefield/surface/quad_metrics.h"
#include "framefield/surface/surface_remesh.h"

namespace framefield {

void RemeshOptions::validate() const {
  using namespace detail;
  constexpr const char* kOwner = "RemeshOptions";
  if (!(target_quads == 0.0 || (target_quads >= 1.0 && target_quads <= 1e8)))
    throw InvalidOption(kOwner, "target_quads", "must be 0 (about 3000) or in [1, 1e8]",
                        option_value(target_quads));
  require_at_least(kOwner, "edge_length", edge_length, 0.0);
  if (target_quads > 0.0 && edge_length > 0.0)
    throw InvalidOption(kOwner, "edge_length",
                        "must be 0 when target_quads is given (give one size, not both)",
                        option_value(edge_length));
  require_in(kOwner, "cross_margin", cross_margin, 0.0, 1000.0);
  require_enum(kOwner, "cross.weights", cross.weights, 2);
  validate_member(kOwner, "grid", [&] { grid.validate(); });
  validate_member(kOwner, "extraction", [&] { extraction.validate(); });
}

void QuadMetricOptions::validate() const {
  detail::require_int_in("QuadMetricOptions", "hausdorff_samples", hausdorff_samples, 1,
                         100000000);
}

}  // namespace framefield
