#include "framefield/core/tri_mesh.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"
#include "framefield/core/primitives.h"

using namespace framefield;

TEST(TriMesh, GridConnectivity) {
  const TriMesh m = make_grid(3, 2);
  EXPECT_EQ(m.num_faces(), 12);
  EXPECT_EQ(m.num_vertices(), 12);
  EXPECT_EQ(euler_characteristic(m), 1);
  EXPECT_EQ(count_boundary_loops(m), 1);
  EXPECT_EQ(count_components(m), 1);
  for (int f = 0; f < m.num_faces(); ++f) {
    EXPECT_NEAR(m.N(f, 2), 1.0, 1e-12);
    for (int i = 0; i < 3; ++i) {
      const int g = m.TT(f, i);
      if (g < 0) continue;
      const int e = m.FE(f, i);
      EXPECT_EQ(m.FE(g, m.edge_index_in_face(g, e)), e);
    }
  }
}

TEST(TriMesh, ClosedMeshesHaveTheirEulerCharacteristic) {
  EXPECT_EQ(euler_characteristic(make_icosphere(2)), 2);
  EXPECT_EQ(euler_characteristic(make_torus(12, 8)), 0);
  EXPECT_EQ(count_boundary_loops(make_torus(12, 8)), 0);
}

TEST(TriMesh, BasesAreOrthonormalAndTangent) {
  const TriMesh m = make_icosphere(2);
  for (int f = 0; f < m.num_faces(); ++f) {
    EXPECT_NEAR(m.B1.row(f).norm(), 1.0, 1e-12);
    EXPECT_NEAR(m.B2.row(f).norm(), 1.0, 1e-12);
    EXPECT_NEAR(m.B1.row(f).dot(m.B2.row(f)), 0.0, 1e-12);
    EXPECT_NEAR(m.B1.row(f).dot(m.N.row(f)), 0.0, 1e-12);
    const Vec3 b1 = m.B1.row(f), b2 = m.B2.row(f), n = m.N.row(f);
    EXPECT_GT(b1.cross(b2).dot(n), 0.999);
  }
}

TEST(TriMesh, TransportMapsTheSharedEdgeOntoItself) {
  const TriMesh m = make_torus(10, 7);
  for (int e = 0; e < m.num_edges(); ++e) {
    const int f0 = m.EF(e, 0), f1 = m.EF(e, 1);
    ASSERT_GE(f1, 0);
    const Vec3 d = (m.V.row(m.EV(e, 1)) - m.V.row(m.EV(e, 0))).transpose();
    const Vec2 in1 = m.to_local(f1, d).normalized();
    const Vec2 in0 = m.to_local(f0, d).normalized();
    EXPECT_NEAR((rotation(m.transport(e)) * in1 - in0).norm(), 0.0, 1e-12);
  }
}

TEST(TriMesh, TransportIsZeroOnAPlaneWithAlignedBases) {
  // All first edges of the grid's faces point along +x or along the diagonal;
  // transport must be the difference of the first-edge angles.
  const TriMesh m = make_grid(4, 4);
  for (int e = 0; e < m.num_edges(); ++e) {
    if (m.is_boundary_edge(e)) continue;
    const int f0 = m.EF(e, 0), f1 = m.EF(e, 1);
    const double a0 = std::atan2(m.B1(f0, 1), m.B1(f0, 0));
    const double a1 = std::atan2(m.B1(f1, 1), m.B1(f1, 0));
    EXPECT_NEAR(wrap_centered(m.transport(e) - (a1 - a0), 2 * kPi), 0.0, 1e-12);
  }
}

TEST(TriMesh, RejectsBadInput) {
  MatXd V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  MatXi F(2, 3);
  F << 0, 1, 2, 1, 3, 2;
  EXPECT_NO_THROW(make_tri_mesh(V, F));

  MatXi out_of_range = F;
  out_of_range(1, 2) = 7;
  EXPECT_THROW(make_tri_mesh(V, out_of_range, "m.off"), InvalidInput);

  MatXi flipped = F;
  flipped.row(1) << 1, 2, 3;
  try {
    make_tri_mesh(V, flipped, "m.off");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("inconsistently oriented"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("m.off"), std::string::npos);
  }

  MatXd nan = V;
  nan(2, 1) = std::nan("");
  EXPECT_THROW(make_tri_mesh(nan, F), InvalidInput);

  MatXd collinear(3, 3);
  collinear << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  MatXi one(1, 3);
  one << 0, 1, 2;
  EXPECT_THROW(make_tri_mesh(collinear, one), InvalidInput);

  MatXi repeated(1, 3);
  repeated << 0, 0, 1;
  EXPECT_THROW(make_tri_mesh(V, repeated), InvalidInput);

  MatXi wrong_shape(2, 4);
  EXPECT_THROW(make_tri_mesh(V, wrong_shape), InvalidInput);
}

TEST(TriMesh, RejectsNonManifoldEdgeAndVertex) {
  // Three triangles on one edge.
  MatXd V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  MatXi F(3, 3);
  F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  EXPECT_THROW(make_tri_mesh(V, F), InvalidInput);

  // Two triangles touching at one vertex (a bow tie).
  MatXd W(5, 3);
  W << 0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0;
  MatXi G(2, 3);
  G << 0, 1, 2, 0, 3, 4;
  try {
    make_tri_mesh(W, G);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("non-manifold vertex 0"), std::string::npos);
  }
}
