#include "framefield/param/integer_rounding.h"

#include <cmath>
#include <vector>

#include "framefield/core/error.h"

namespace framefield {

MatXd integer_constraint_basis(const MatXd& D, int n) {
  if (D.rows() == 0) return MatXd::Identity(n, n);
  MatXd A = D;
  std::vector<int> pivot_col;
  std::vector<char> is_pivot(n, 0);
  int rank = 0;
  while (rank < A.rows()) {
    int br = -1, bc = -1;
    double best = 0.0;
    bool unit = false;
    for (int r = rank; r < A.rows() && !unit; ++r)
      for (int c = 0; c < n; ++c) {
        const double a = std::abs(A(r, c));
        if (a < 1e-9) continue;
        if (std::abs(a - 1.0) < 1e-12) {
          br = r, bc = c, unit = true;
          break;
        }
        if (a > best) best = a, br = r, bc = c;
      }
    if (br < 0) break;
    A.row(br).swap(A.row(rank));
    A.row(rank) /= A(rank, bc);
    for (int r = 0; r < A.rows(); ++r)
      if (r != rank && A(r, bc) != 0.0) A.row(r) -= A(r, bc) * A.row(rank);
    pivot_col.push_back(bc);
    is_pivot[bc] = 1;
    ++rank;
  }
  std::vector<int> free_cols;
  for (int c = 0; c < n; ++c)
    if (!is_pivot[c]) free_cols.push_back(c);
  MatXd P = MatXd::Zero(n, static_cast<int>(free_cols.size()));
  for (size_t j = 0; j < free_cols.size(); ++j) {
    P(free_cols[j], static_cast<int>(j)) = 1.0;
    for (int i = 0; i < rank; ++i)
      P(pivot_col[i], static_cast<int>(j)) = -A(i, free_cols[j]);
  }
  return P;
}

VecXd round_integers_greedily(const MatXd& S, const VecXd& g, const std::string& what) {
  return round_integers_greedily(S, g, {}, what);
}

VecXd round_integers_greedily(const MatXd& S, const VecXd& g,
                              const std::vector<RoundingCondition>& conditions,
                              const std::string& what, VecXd* relaxed) {
  const int m = static_cast<int>(S.rows());
  VecXd w = VecXd::Zero(m);
  if (relaxed) *relaxed = w;
  if (m == 0) return w;
  MatXd Sw = S;
  // A tiny shift keeps unknowns the energy does not see (none in a well-posed map) at 0.
  const double shift = 1e-12 * std::max(1.0, Sw.diagonal().cwiseAbs().maxCoeff());
  Sw.diagonal().array() += shift;
  Eigen::LLT<MatXd> llt(Sw);
  if (llt.info() != Eigen::Success)
    throw SolverError(what + ": the reduced integer system is not positive definite");
  MatXd cov = llt.solve(MatXd::Identity(m, m));
  w = cov * g;
  if (relaxed) *relaxed = w;
  const double scale = cov.diagonal().cwiseAbs().maxCoeff();
  for (const RoundingCondition& c : conditions) {
    const VecXd sc = cov * c.r;
    const double var = c.r.dot(sc);
    if (!(var > 1e-12 * scale * std::max(1.0, c.r.squaredNorm()))) continue;  // dependent
    w += sc * ((c.value - c.r.dot(w)) / var);
    cov.noalias() -= sc * (sc.transpose() / var);
  }
  std::vector<char> fixed(m, 0);
  for (int step = 0; step < m; ++step) {
    int j = -1;
    double best = 2.0;
    for (int i = 0; i < m; ++i) {
      if (fixed[i]) continue;
      const double d = std::abs(w(i) - std::round(w(i)));
      if (d < best) best = d, j = i;
    }
    const double z = std::round(w(j));
    const double cjj = cov(j, j);
    fixed[j] = 1;
    if (!conditions.empty() && !(cjj > 1e-12 * scale)) {  // determined by the conditions
      w(j) = z;
      continue;
    }
    if (!(cjj > 0.0)) throw SolverError(what + ": greedy rounding lost positive definiteness");
    const VecXd cj = cov.col(j);
    w += cj * ((z - w(j)) / cjj);
    cov.noalias() -= cj * (cj.transpose() / cjj);
    w(j) = z;
  }
  return w;
}

VecXd integer_values(const MatXd& P, const VecXd& w, const std::string& what) {
  const int n = static_cast<int>(P.rows());
  VecXd x = P.cols() > 0 ? VecXd(P * w) : VecXd(VecXd::Zero(n));
  for (int i = 0; i < n; ++i) {
    const double r = std::round(x(i));
    if (!(std::abs(x(i) - r) <= 1e-6))
      throw SolverError(what + ": integer unknown " + std::to_string(i) +
                        " is fixed by the seam constraints to the non-integer " +
                        std::to_string(x(i)));
    x(i) = r;
  }
  return x;
}

}  // namespace framefield
