#pragma once
/// \file line_search.h
/// Internal: the fold-free solver's line search along a direction d from x, limited
/// to before the first inversion (a_max from injectivity.h, Smith & Schaefer 2015)
/// and backtracked until the energy drops enough (Armijo; docs/deformation.md).

#include <functional>
#include <limits>

namespace framefield {
namespace detail {

/// The sufficient-decrease constant c1 of the Armijo test.
constexpr double armijo_c1 = 1e-4;

struct LineSearchResult {
  bool found = false;        ///< a step with a sufficient decrease was found
  bool first_trial = false;  ///< it was the first (longest) step tried
  double step = 0.0;         ///< the step a accepted (meaningless if !found)
  double energy = std::numeric_limits<double>::infinity();  ///< energy_at(step)
};

/// Tries a = min(1, 0.9 a_max), then halves it (at most 60 trials, while a > 0), and
/// accepts the first a with a finite energy_at(a) <= energy + 1e-4 a slope.
/// \param a_max the largest step that inverts no face (> 0, may be +inf).
/// \param energy the energy at a = 0; \param slope its derivative along d (< 0).
/// \param energy_at evaluates the energy at x + a d (+inf where it is undefined); the
///   last call is at the accepted step, so the caller may keep what it computed there.
LineSearchResult backtracking_before_inversion(double a_max, double energy, double slope,
                                               const std::function<double(double)>& energy_at);

}  // namespace detail
}  // namespace framefield
