#include "framefield/deform/detail/line_search.h"

#include <algorithm>
#include <cmath>

namespace framefield {
namespace detail {

LineSearchResult backtracking_before_inversion(double a_max, double energy, double slope,
                                               const std::function<double(double)>& energy_at) {
  LineSearchResult r;
  double a = std::min(1.0, 0.9 * a_max);
  for (int k = 0; k < 60 && a > 0.0; ++k, a *= 0.5) {
    const double e = energy_at(a);
    r.energy = e;
    if (std::isfinite(e) && e <= energy + armijo_c1 * a * slope) {
      r.found = true;
      r.first_trial = k == 0;
      r.step = a;
      return r;
    }
  }
  r.step = a;
  return r;
}

}  // namespace detail
}  // namespace framefield
