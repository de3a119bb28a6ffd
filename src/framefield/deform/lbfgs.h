#pragma once
/// \file lbfgs.h
/// Limited-memory BFGS directions (Nocedal & Wright, Algorithm 7.4) with a
/// user-supplied initial inverse Hessian H0: the fold-free deformation uses the
/// factored global matrix of the local/global iteration, so H0 g is one
/// back-substitution and a full step of the first iteration is exactly one
/// local/global step (Liu et al. 2017, "Quasi-Newton methods for real-time
/// simulation of hyperelastic materials").

#include <deque>
#include <functional>

#include "framefield/core/types.h"

namespace framefield {

class LbfgsHistory {
 public:
  /// \param memory number of (s, y) pairs kept (>= 1). \throw InvalidInput
  explicit LbfgsHistory(int memory);

  /// Records s = x_{k+1} - x_k and y = g_{k+1} - g_k; a pair with s.y <= 0 (the
  /// energy is not convex along s) is skipped. Returns whether it was kept.
  bool push(const VecXd& s, const VecXd& y);
  void clear();
  int size() const { return static_cast<int>(s_.size()); }

  /// The quasi-Newton direction -H g, H0 applied through `apply_h0`.
  VecXd direction(const VecXd& g, const std::function<VecXd(const VecXd&)>& apply_h0) const;

 private:
  int memory_;
  std::deque<VecXd> s_, y_;
  std::deque<double> rho_;
};

}  // namespace framefield
