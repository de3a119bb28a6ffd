#include "framefield/deform/anderson.h"

#include <string>

#include <Eigen/QR>

#include "framefield/core/error.h"

namespace framefield {

AndersonAcceleration::AndersonAcceleration(int depth) : depth_(depth) {
  if (depth < 1)
    throw InvalidInput("AndersonAcceleration: depth must be >= 1, got " + std::to_string(depth));
}

void AndersonAcceleration::push(const VecXd& x, const VecXd& g) {
  if (x.size() != g.size() || (!x_.empty() && x.size() != x_.front().size()))
    throw InvalidInput("AndersonAcceleration::push: sizes differ (x " + std::to_string(x.size()) +
                       ", g " + std::to_string(g.size()) + ")");
  x_.push_back(x);
  g_.push_back(g);
  while (static_cast<int>(x_.size()) > depth_ + 1) {
    x_.pop_front();
    g_.pop_front();
  }
}

void AndersonAcceleration::clear() {
  x_.clear();
  g_.clear();
}

VecXd AndersonAcceleration::extrapolate() const {
  const int k = static_cast<int>(x_.size()) - 1;
  if (k < 1) return g_.empty() ? VecXd() : g_.back();
  const Eigen::Index n = x_.front().size();
  MatXd dF(n, k), dG(n, k);
  for (int j = 0; j < k; ++j) {
    dG.col(j) = g_[j + 1] - g_[j];
    dF.col(j) = dG.col(j) - (x_[j + 1] - x_[j]);
  }
  const VecXd f = g_.back() - x_.back();
  // Normalise the columns so the rank decision does not depend on their scale.
  VecXd scale(k);
  for (int j = 0; j < k; ++j) {
    scale(j) = dF.col(j).norm();
    if (scale(j) > 0.0) dF.col(j) /= scale(j);
  }
  Eigen::ColPivHouseholderQR<MatXd> qr(dF);
  qr.setThreshold(1e-10);
  VecXd gamma = qr.solve(f);
  for (int j = 0; j < k; ++j) gamma(j) = scale(j) > 0.0 ? gamma(j) / scale(j) : 0.0;
  return g_.back() - dG * gamma;
}

}  // namespace framefield
