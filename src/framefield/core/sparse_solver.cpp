#include "framefield/core/sparse_solver.h"

#include <Eigen/SparseCholesky>

#include "framefield/core/error.h"

#ifdef FRAMEFIELD_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace framefield {

struct SpdSolver::Impl {
#ifdef FRAMEFIELD_HAVE_CHOLMOD
  Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> solver;
#else
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> solver;
#endif
  bool factored = false;
};

SpdSolver::SpdSolver() : impl_(std::make_unique<Impl>()) {}
SpdSolver::~SpdSolver() = default;
SpdSolver::SpdSolver(SpdSolver&&) noexcept = default;
SpdSolver& SpdSolver::operator=(SpdSolver&&) noexcept = default;

const char* SpdSolver::backend() {
#ifdef FRAMEFIELD_HAVE_CHOLMOD
  return "cholmod";
#else
  return "eigen-ldlt";
#endif
}

void SpdSolver::factor(const SpMat& A, const std::string& what) {
  what_ = what;
  if (A.rows() != A.cols()) throw SolverError(what + ": matrix is not square");
  if (A.rows() == 0) throw SolverError(what + ": empty system");
  impl_->solver.compute(A);
  if (impl_->solver.info() != Eigen::Success)
    throw SolverError(what + ": Cholesky factorisation failed (matrix not positive definite)");
  impl_->factored = true;
}

MatXd SpdSolver::solve(const MatXd& B) const {
  if (!impl_->factored) throw SolverError(what_ + ": solve() before factor()");
  MatXd X = impl_->solver.solve(B);
  if (impl_->solver.info() != Eigen::Success || !X.allFinite())
    throw SolverError(what_ + ": triangular solve failed");
  return X;
}

}  // namespace framefield
