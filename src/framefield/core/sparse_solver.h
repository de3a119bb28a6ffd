#pragma once
/// \file sparse_solver.h
/// One sparse symmetric positive definite solver for the whole library:
/// CHOLMOD's simplicial Cholesky (LL^T) where available, Eigen's SimplicialLDLT otherwise.

#include <memory>
#include <string>

#include "framefield/core/types.h"

namespace framefield {

/// Factor once, solve many times.
class SpdSolver {
 public:
  SpdSolver();
  ~SpdSolver();
  SpdSolver(SpdSolver&&) noexcept;
  SpdSolver& operator=(SpdSolver&&) noexcept;

  /// Factors the symmetric positive definite matrix A (only its lower triangle is read).
  /// \param what names the system in the error message.
  /// \throw SolverError if A is not positive definite or the factorisation fails.
  void factor(const SpMat& A, const std::string& what);

  /// Factors a matrix with the sparsity pattern of the last factor() call again,
  /// reusing its ordering and symbolic analysis (only the numeric factorisation).
  /// \throw SolverError as factor(), or if factor() was never called or the size differs.
  void refactor(const SpMat& A);

  /// Solves A X = B for every column of B. \throw SolverError
  MatXd solve(const MatXd& B) const;

  /// Name of the backend in use ("cholmod-simplicial" or "eigen-ldlt").
  static const char* backend();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string what_;
};

}  // namespace framefield
