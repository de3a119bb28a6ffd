#pragma once
/// \file integer_rounding.h
/// Greedy rounding of the integer unknowns of a seamless map on the small dense system left
/// once the continuous unknowns are eliminated (docs/parametrization.md §6).

#include <string>
#include <vector>

#include "framefield/core/types.h"

namespace framefield {

/// Basis of the integer solutions of D x = 0: x = P w, by Gauss-Jordan elimination that
/// prefers pivots of magnitude 1, so that P is integer (and the dependent unknowns of an
/// integer w are integer) whenever D allows it.
/// \param D m x n with integer entries (m may be 0). \return n x (n - rank D).
MatXd integer_constraint_basis(const MatXd& D, int n);

/// Minimises 1/2 w^T S w - g^T w over integer w, greedily: the relaxed minimiser is computed
/// once; then, one at a time, the free unknown nearest to an integer is fixed to it and the
/// others follow (a rank-one update of the inverse, so n unknowns cost O(n^3) in all).
/// \param S n x n symmetric positive semi-definite; \param g n.
/// \param what names the system in error messages.
/// \return n integers (as doubles, exact).
/// \throw SolverError if S is not positive definite.
VecXd round_integers_greedily(const MatXd& S, const VecXd& g, const std::string& what);

/// A linear condition r . w = value on the integer unknowns (r integer, value integer).
struct RoundingCondition {
  VecXd r;
  double value = 0.0;
};

/// The same with conditions that hold exactly in the result: they are eliminated first as
/// integer substitutions w = P z + w0 (Gauss-Jordan taking only pivots of magnitude 1, so P
/// and w0 are integer and every integer z gives an integer w), then z is rounded greedily
/// on the system P^T S P. A condition that has no coefficient of magnitude 1 left after the
/// earlier ones (dependent, contradictory or not unimodular) is skipped. Used to keep two
/// singular vertices off one integer point (integer_grid_map).
/// \throw InvalidInput if a condition's r does not have n entries.
/// \param relaxed if not null, receives the unconditioned relaxed minimiser S^-1 g.
VecXd round_integers_greedily(const MatXd& S, const VecXd& g,
                              const std::vector<RoundingCondition>& conditions,
                              const std::string& what, VecXd* relaxed = nullptr);

/// x = P w rounded to the exact integers it must be.
/// \throw SolverError if an entry is more than 1e-6 away from an integer.
VecXd integer_values(const MatXd& P, const VecXd& w, const std::string& what);

}  // namespace framefield
