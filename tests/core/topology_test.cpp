#include "framefield/core/topology.h"

#include <gtest/gtest.h>

#include <vector>

#include "framefield/core/error.h"
#include "framefield/core/primitives.h"

using namespace framefield;

namespace {

// Three pieces in a scrambled face order: a quad (faces 0 and 3), a lone triangle (face 1)
// that touches the quad at no vertex, and a triangle (face 2) that shares one edge with
// face 4, plus an unused vertex (9).
TriMesh three_pieces() {
  MatXd V(12, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,  // quad 0..3
      3, 0, 0, 4, 0, 0, 3, 1, 0,            // lone triangle 4..6
      6, 0, 0, 7, 0, 0,                     // pair 7, 8 (+ 10, 11)
      9, 9, 0,                              // unused 9
      7, 1, 0, 6, 1, 0;
  MatXi F(5, 3);
  F << 0, 1, 2,   // quad
      4, 5, 6,    // lone
      7, 8, 10,   // pair
      0, 2, 3,    // quad
      7, 10, 11;  // pair
  return make_tri_mesh(V, F, "three_pieces");
}

}  // namespace

TEST(Topology, ComponentsAreNumberedByTheirFirstFace) {
  const TriMesh m = three_pieces();
  const FaceComponents c = face_components(m);
  ASSERT_EQ(c.count(), 3);
  EXPECT_EQ(c.label, (std::vector<int>{0, 1, 2, 0, 2}));
  EXPECT_EQ(c.size, (std::vector<int>{2, 1, 2}));
  EXPECT_EQ(count_components(m), 3);
}

TEST(Topology, VerticesTakeTheComponentOfTheirFaces) {
  const TriMesh m = three_pieces();
  EXPECT_EQ(vertex_components(m), (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 2, 2, -1, 2, 2}));
  const FaceComponents c = face_components(m);
  EXPECT_EQ(vertex_components(m, c), vertex_components(m));
}

TEST(Topology, ClosedAndOpenSurfacesAreOneComponent) {
  for (const TriMesh& m : {make_grid(5, 3), make_icosphere(2), make_torus(12, 8)}) {
    const FaceComponents c = face_components(m);
    ASSERT_EQ(c.count(), 1);
    EXPECT_EQ(c.size[0], m.num_faces());
    for (int l : c.label) EXPECT_EQ(l, 0);
    for (int l : vertex_components(m)) EXPECT_EQ(l, 0);
  }
}

TEST(Topology, AMeshWithoutFacesHasNoComponent) {
  const TriMesh empty;
  EXPECT_EQ(face_components(empty).count(), 0);
  EXPECT_TRUE(vertex_components(empty).empty());
}

TEST(Topology, VertexComponentsRefuseLabelsOfAnotherMesh) {
  const TriMesh m = three_pieces();
  const FaceComponents other = face_components(make_grid(2, 2));
  EXPECT_THROW(vertex_components(m, other), InvalidInput);
}
