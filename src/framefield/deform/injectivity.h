#pragma once
/// \file injectivity.h
/// Largest steps that keep every triangle's orientation (Smith & Schaefer 2015,
/// "Bijective parameterization with free boundaries", §4): along p + a d the signed
/// area of a triangle in a fixed plane is a quadratic in a, so its first positive
/// root bounds the step.

#include "framefield/core/types.h"

namespace framefield {

/// Smallest positive root of q a^2 + b a + c for c > 0; +inf if there is none.
double first_positive_root(double q, double b, double c);

/// Twice the signed area in (x, y) of face f under positions P (#V x >= 2).
double signed_area2(const MatXd& P, const MatXi& F, int f);

/// The largest a > 0 such that every face keeps a positive signed area in the plane
/// with unit normal N.row(f) (#F x 3) on [0, a) along P + a D (#V x 3); +inf if the
/// motion never degenerates a face. With N = +z for every face this is the planar
/// case. Faces with a non-positive area at a = 0 give 0.
double max_step_keeping_orientation(const MatXd& P, const MatXd& D, const MatXi& F,
                                    const MatXd& N);

/// Planar special case (normal +z for every face; P and D #V x >= 2).
double max_step_keeping_orientation_2d(const MatXd& P, const MatXd& D, const MatXi& F);

}  // namespace framefield
