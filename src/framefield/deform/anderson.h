#pragma once
/// \file anderson.h
/// Anderson acceleration (type II, Walker & Ni 2011) of a fixed-point map x -> g(x),
/// used by FrameDeformer on the local/global map (as in Peng et al. 2018, "Anderson
/// acceleration for geometry optimization and physics simulation").

#include <deque>

#include "framefield/core/types.h"

namespace framefield {

/// Keeps the last depth + 1 pairs (x_i, g(x_i)) and proposes
/// x = g_k - sum_j gamma_j (g_{j+1} - g_j), with gamma minimising
/// ||f_k - sum_j gamma_j (f_{j+1} - f_j)||, f_i = g_i - x_i.
class AndersonAcceleration {
 public:
  /// \param depth number of differences used (>= 1).
  /// \throw InvalidInput if depth < 1.
  explicit AndersonAcceleration(int depth);

  /// Records an iterate and its image under the map; both must have the same size
  /// as every earlier pair (\throw InvalidInput otherwise).
  void push(const VecXd& x, const VecXd& g);
  /// Forgets every pair.
  void clear();
  /// True once two pairs are stored.
  bool ready() const { return x_.size() >= 2; }
  /// The accelerated iterate. \pre ready()
  VecXd extrapolate() const;

 private:
  int depth_;
  std::deque<VecXd> x_, g_;
};

}  // namespace framefield
