#include "framefield/param/integer_rounding.h"

#include <algorithm>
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

namespace {

// The greedy rounding of 1/2 w^T S w - g^T w without conditions (see the header).
VecXd round_free(const MatXd& S, const VecXd& g, const std::string& what, VecXd* relaxed) {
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
    if (!(cjj > 0.0)) throw SolverError(what + ": greedy rounding lost positive definiteness");
    const VecXd cj = cov.col(j);
    w += cj * ((z - w(j)) / cjj);
    cov.noalias() -= cj * (cj.transpose() / cjj);
    w(j) = z;
  }
  return w;
}

}  // namespace

VecXd round_integers_greedily(const MatXd& S, const VecXd& g,
                              const std::vector<RoundingCondition>& conditions,
                              const std::string& what, VecXd* relaxed) {
  const int m = static_cast<int>(S.rows());
  if (conditions.empty() || m == 0) return round_free(S, g, what, relaxed);
  if (relaxed) {
    MatXd Sw = S;
    Sw.diagonal().array() += 1e-12 * std::max(1.0, Sw.diagonal().cwiseAbs().maxCoeff());
    Eigen::LLT<MatXd> llt(Sw);
    if (llt.info() != Eigen::Success)
      throw SolverError(what + ": the reduced integer system is not positive definite");
    *relaxed = llt.solve(g);
  }
  // The conditions as exact integer substitutions: Gauss-Jordan with unit pivots only, so
  // that w = P z + w0 with P and w0 integer; a condition left with no unit coefficient by
  // the earlier ones (dependent, contradictory or not unimodular) is skipped.
  const int k = static_cast<int>(conditions.size());
  MatXd A(k, m);
  VecXd c(k);
  for (int i = 0; i < k; ++i) {
    if (conditions[i].r.size() != m)
      throw InvalidInput(what + ": rounding condition " + std::to_string(i) + " has " +
                         std::to_string(conditions[i].r.size()) + " coefficients, not " +
                         std::to_string(m));
    A.row(i) = conditions[i].r.transpose();
    c(i) = conditions[i].value;
  }
  std::vector<int> pivot_of_row(k, -1);
  std::vector<char> is_pivot(m, 0);
  for (int i = 0; i < k; ++i) {
    int col = -1;
    for (int j = 0; j < m && col < 0; ++j)
      if (!is_pivot[j] && std::abs(std::abs(A(i, j)) - 1.0) < 1e-9) col = j;
    if (col < 0) continue;
    const double p = A(i, col);
    A.row(i) /= p;
    c(i) /= p;
    for (int r = 0; r < k; ++r)
      if (r != i && A(r, col) != 0.0) {
        const double f = A(r, col);
        A.row(r) -= f * A.row(i);
        c(r) -= f * c(i);
      }
    pivot_of_row[i] = col;
    is_pivot[col] = 1;
  }
  std::vector<int> free_cols;
  for (int j = 0; j < m; ++j)
    if (!is_pivot[j]) free_cols.push_back(j);
  const int n = static_cast<int>(free_cols.size());
  MatXd P = MatXd::Zero(m, n);
  VecXd w0 = VecXd::Zero(m);
  for (int j = 0; j < n; ++j) P(free_cols[j], j) = 1.0;
  for (int i = 0; i < k; ++i) {
    const int col = pivot_of_row[i];
    if (col < 0) continue;
    w0(col) = c(i);
    for (int j = 0; j < n; ++j) P(col, j) = -A(i, free_cols[j]);
  }
  const MatXd SP = S * P;
  const VecXd z = round_free(P.transpose() * SP, P.transpose() * (g - S * w0), what, nullptr);
  VecXd w = P * z + w0;
  for (int i = 0; i < m; ++i) w(i) = std::round(w(i));
  return w;
}

VecXd round_integers_greedily(const MatXd& S, const VecXd& g, const std::string& what) {
  return round_free(S, g, what, nullptr);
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
