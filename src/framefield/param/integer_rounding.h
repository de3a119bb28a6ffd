#pragma once
/// \file integer_rounding.h
/// Greedy rounding of the integer unknowns of a seamless map on the small dense system left
/// once the continuous unknowns are eliminated (docs/parametrization.md §6).

#include <string>

#include "framefield/core/types.h"

namespace framefield {

/// Minimises 1/2 x^T S x - g^T x subject to D x = 0 with x integer, greedily: the relaxed
/// minimiser is computed once; then, one at a time, the free unknown nearest to an integer is
/// fixed to it and the others follow (a rank-one update of the inverse, so n unknowns cost
/// O(n^3) in all). The constraints are eliminated first by Gauss-Jordan with unit pivots,
/// so that the dependent unknowns stay integer.
/// \param S n x n symmetric positive semi-definite; \param g n; \param D m x n with integer
///   entries (m may be 0).
/// \param what names the system in error messages.
/// \return n integers (as doubles, exact).
/// \throw SolverError if the reduced system is not positive definite or a dependent unknown
///   does not come out integer.
VecXd round_integers_greedily(const MatXd& S, const VecXd& g, const MatXd& D,
                              const std::string& what);

}  // namespace framefield
