#include "framefield/core/laplacian.h"

#include <gtest/gtest.h>

#include "framefield/core/primitives.h"

using namespace framefield;

TEST(Laplacian, CotanKillsConstantsAndIntegratesGradients) {
  const TriMesh m = make_grid(5, 4, 2.0, 1.0);
  const SpMat K = cotan_laplacian(m);
  const VecXd ones = VecXd::Ones(m.num_vertices());
  EXPECT_NEAR((K * ones).norm(), 0.0, 1e-12);
  // f = x has |grad f|^2 = 1 over an area of 2.
  const VecXd x = m.V.col(0);
  EXPECT_NEAR(x.dot(K * x), 2.0, 1e-12);
  // Interior rows vanish on linear functions.
  const VecXd Kx = K * x;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (!m.boundary_vertex(v)) {
      EXPECT_NEAR(Kx(v), 0.0, 1e-12);
    }
  EXPECT_NEAR((SpMat(K.transpose()) - K).norm(), 0.0, 1e-14);
}

TEST(Laplacian, AreasAndFaceLaplacian) {
  const TriMesh m = make_icosphere(2);
  EXPECT_NEAR(vertex_areas(m).sum(), m.total_area(), 1e-12);
  const SpMat L = face_laplacian(m, FaceWeights::geometric);
  EXPECT_NEAR((L * VecXd::Ones(m.num_faces())).norm(), 0.0, 1e-12);
  const SpMat U = uniform_laplacian(m);
  EXPECT_NEAR((U * VecXd::Ones(m.num_vertices())).norm(), 0.0, 1e-12);
}
