#include "framefield/core/sparse_solver.h"

#include <gtest/gtest.h>

#include <string>

#include "framefield/core/error.h"
#include "framefield/core/laplacian.h"
#include "framefield/core/primitives.h"

using namespace framefield;

// SpdSolver is core's; it is exercised here because the field solves depend on it.
TEST(SpdSolver, SolvesCotanSystemFromItsLowerTriangle) {
  const TriMesh m = make_torus(30, 12);
  SpMat K = cotan_laplacian(m);
  const VecXd M = vertex_areas(m);
  for (int i = 0; i < K.rows(); ++i) K.coeffRef(i, i) += 1e-3 * M(i);
  const SpMat lower = K.triangularView<Eigen::Lower>();
  SpdSolver solver;
  solver.factor(lower, "cotan");
  const MatXd B = MatXd::Random(K.rows(), 2);
  const MatXd X = solver.solve(B);
  EXPECT_LT((K * X - B).norm(), 1e-10 * B.norm());
  EXPECT_NE(std::string(SpdSolver::backend()), "");
}

TEST(SpdSolver, RejectsSingularAndUnfactored) {
  SpdSolver solver;
  EXPECT_THROW(solver.solve(MatXd::Ones(2, 1)), SolverError);
  SpMat A(2, 2);
  A.insert(0, 0) = 1.0;
  A.insert(1, 1) = 0.0;
  EXPECT_THROW(solver.factor(A, "singular"), SolverError);
  EXPECT_THROW(solver.factor(SpMat(2, 3), "rect"), SolverError);
}
