#include "framefield/core/sparse_solver.h"

#include <Eigen/SparseCholesky>

#include "framefield/core/error.h"

#ifdef FRAMEFIELD_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace framefield {

struct SpdSolver::Impl {
#ifdef FRAMEFIELD_HAVE_CHOLMOD
  // Simplicial, not supernodal: on the face- and vertex-graph systems of the library
  // (up to a few 10^5 unknowns, little fill) the supernodal factorisation spends more
  // time in BLAS calls on small supernodes than it saves; measured (bench/field, reference
  // BLAS, 2 cores) 1.6-4x slower on a 20k-vertex cotan system and 5x on an 18k-face
  // field system.
  Eigen::CholmodSimplicialLLT<SpMat, Eigen::Lower> solver;
#else
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> solver;
#endif
  bool factored = false;
};

SpdSolver::SpdSolver() : impl_(std::make_unique<Impl>()) {
#ifdef FRAMEFIELD_HAVE_CHOLMOD
  // The library never prints: failures are reported through info() and SolverError.
  impl_->solver.cholmod().print = 0;
#endif
}
SpdSolver::~SpdSolver() = default;
SpdSolver::SpdSolver(SpdSolver&&) noexcept = default;
SpdSolver& SpdSolver::operator=(SpdSolver&&) noexcept = default;

const char* SpdSolver::backend() {
#ifdef FRAMEFIELD_HAVE_CHOLMOD
  return "cholmod-simplicial";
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

void SpdSolver::refactor(const SpMat& A) {
  if (!impl_->factored) throw SolverError(what_ + ": refactor() before factor()");
  if (A.rows() != impl_->solver.rows() || A.cols() != impl_->solver.cols())
    throw SolverError(what_ + ": refactor() with a matrix of another size");
  impl_->solver.factorize(A);
  if (impl_->solver.info() != Eigen::Success) {
    impl_->factored = false;
    throw SolverError(what_ + ": Cholesky factorisation failed (matrix not positive definite)");
  }
}

MatXd SpdSolver::solve(const MatXd& B) const {
  if (!impl_->factored) throw SolverError(what_ + ": solve() before factor()");
  MatXd X = impl_->solver.solve(B);
  if (impl_->solver.info() != Eigen::Success || !X.allFinite())
    throw SolverError(what_ + ": triangular solve failed");
  return X;
}

}  // namespace framefield
