#include "framefield/deform/lbfgs.h"

#include <string>
#include <vector>

#include "framefield/core/error.h"

namespace framefield {

LbfgsHistory::LbfgsHistory(int memory) : memory_(memory) {
  if (memory < 1)
    throw InvalidInput("LbfgsHistory: memory must be >= 1, got " + std::to_string(memory));
}

bool LbfgsHistory::push(const VecXd& s, const VecXd& y) {
  if (s.size() != y.size() || (!s_.empty() && s.size() != s_.front().size()))
    throw InvalidInput("LbfgsHistory::push: vectors of different sizes");
  const double sy = s.dot(y);
  if (!(sy > 1e-14 * s.norm() * y.norm())) return false;
  s_.push_back(s);
  y_.push_back(y);
  rho_.push_back(1.0 / sy);
  if (static_cast<int>(s_.size()) > memory_) {
    s_.pop_front();
    y_.pop_front();
    rho_.pop_front();
  }
  return true;
}

void LbfgsHistory::clear() {
  s_.clear();
  y_.clear();
  rho_.clear();
}

VecXd LbfgsHistory::direction(const VecXd& g,
                              const std::function<VecXd(const VecXd&)>& apply_h0) const {
  const int k = size();
  VecXd q = g;
  std::vector<double> alpha(k);
  for (int i = k - 1; i >= 0; --i) {
    alpha[i] = rho_[i] * s_[i].dot(q);
    q -= alpha[i] * y_[i];
  }
  VecXd r = apply_h0(q);
  for (int i = 0; i < k; ++i) {
    const double beta = rho_[i] * y_[i].dot(r);
    r += (alpha[i] - beta) * s_[i];
  }
  return -r;
}

}  // namespace framefield
