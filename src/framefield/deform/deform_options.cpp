// DeformOptions::validate(): the ranges of the deformation's options, checked in one place.
#include "framefield/core/detail/option_checks.h"
#include "framefield/deform/frame_deformer.h"

namespace framefield {

void DeformOptions::validate() const {
  using namespace detail;
  constexpr const char* kOwner = "DeformOptions";
  require_at_least(kOwner, "lambda", lambda, 0.0);
  require_int_in(kOwner, "max_iterations", max_iterations, 0, 1000000);
  require_at_least(kOwner, "tolerance", tolerance, 0.0);
  require_above(kOwner, "fidelity", fidelity, 0.0);
  require_at_least(kOwner, "perturbation", perturbation, 0.0);
  require_above_at_most(kOwner, "barrier_threshold", barrier_threshold, 0.0, 1.0);
  require_above(kOwner, "barrier_weight", barrier_weight, 0.0);
  require_int_in(kOwner, "lbfgs_memory", lbfgs_memory, 1);
  require_int_in(kOwner, "anderson_depth", anderson_depth, 1);
  require_above(kOwner, "pin_weight", pin_weight, 0.0);
}

}  // namespace framefield
