#include "framefield/param/cut_graph.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framefield/core/error.h"
#include "framefield/core/primitives.h"
#include "framefield/field/frame_field_interpolation.h"
#include "param_test_util.h"

using namespace framefield;
using namespace framefield::test;

namespace {

// Euler characteristic of the mesh cut open along the cut graph: copies - edges + faces,
// where a cut edge counts twice.
int cut_mesh_euler(const TriMesh& m, const CombedCut& c) {
  int edges = 0;
  for (int e = 0; e < m.num_edges(); ++e) edges += c.cut_edge(e) ? 2 : 1;
  return static_cast<int>(c.copy_vertex.size()) - edges + m.num_faces();
}

VecXd smooth_field(const TriMesh& m) { return smooth_cross_field(m, {}, {}); }

}  // namespace

TEST(CombAndCut, PlaneWithConstantFieldHasNoCutAndNoSingularity) {
  const TriMesh m = make_grid(6, 5);
  VecXd theta(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f)
    theta(f) = 0.3 - std::atan2(m.B1(f, 1), m.B1(f, 0));  // 0.3 rad in global xy
  const CombedCut c = comb_and_cut(m, theta);
  EXPECT_EQ(c.cut_edge.sum(), 0);
  EXPECT_EQ(c.singular.sum(), 0);
  EXPECT_EQ(c.edge_rotation.cwiseAbs().sum(), 0);
  EXPECT_EQ(c.copy_vertex.size(), m.num_vertices());
  EXPECT_EQ(c.num_branches, 0);
}

TEST(CombAndCut, ClosedMeshesAreCutIntoDisksThroughEverySingularity) {
  for (const char* name : {"icosphere", "torus", "3holes.off"}) {
    const TriMesh m = std::string(name) == "icosphere" ? make_icosphere(3)
                      : std::string(name) == "torus"   ? make_torus(30, 12)
                                                       : read_mesh(mesh_path(name));
    const CombedCut c = comb_and_cut(m, smooth_field(m));
    EXPECT_NEAR(c.index.sum(), euler_characteristic(m), 1e-9) << name;
    EXPECT_EQ(cut_mesh_euler(m, c), 1) << name;  // one topological disk
    std::vector<int> cut_degree(m.num_vertices(), 0);
    for (int e = 0; e < m.num_edges(); ++e)
      if (c.cut_edge(e)) ++cut_degree[m.EV(e, 0)], ++cut_degree[m.EV(e, 1)];
    const int singular = c.singular.sum();
    for (int v = 0; v < m.num_vertices(); ++v) {
      if (c.singular(v) && singular > 1) {
        EXPECT_GE(cut_degree[v], 1) << name << " vertex " << v;
      }
      if (cut_degree[v] == 1) {  // a dangling end of the cut is a singularity
        EXPECT_TRUE(c.singular(v)) << name << " vertex " << v;
      }
    }
    for (int e = 0; e < m.num_edges(); ++e) {
      if (!c.cut_edge(e)) {
        EXPECT_EQ(c.edge_rotation(e), 0) << name << " edge " << e;
      }
      EXPECT_EQ(c.cut_edge(e) != 0, c.edge_branch(e) >= 0) << name << " edge " << e;
    }
  }
}

TEST(CombAndCut, RejectsBadAngles) {
  const TriMesh m = make_grid(2, 2);
  EXPECT_THROW(comb_and_cut(m, VecXd::Zero(3)), InvalidInput);
  VecXd t = VecXd::Zero(m.num_faces());
  t(2) = std::nan("");
  EXPECT_THROW(comb_and_cut(m, t), InvalidInput);
}
