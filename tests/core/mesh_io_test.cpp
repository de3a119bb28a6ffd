#include "framefield/core/mesh_io.h"

#include <gtest/gtest.h>

#include <fstream>

#include "framefield/core/error.h"

using namespace framefield;

TEST(MeshIo, ReadsTheBundledSampleMeshes) {
  const TriMesh m = read_mesh(std::string(FRAMEFIELD_SOURCE_DIR) + "/meshes/bunny_npm.off");
  EXPECT_EQ(m.num_vertices(), 1839);
  EXPECT_EQ(m.num_faces(), 3674);
  EXPECT_EQ(euler_characteristic(m), 2);
}

TEST(MeshIo, ObjRoundTripWithTextureCoordinates) {
  MatXd V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  MatXi F(1, 3);
  F << 0, 1, 2;
  MatXd TC(3, 2);
  TC << 0, 0, 1, 0, 0, 1;
  const std::string path = "roundtrip.obj";
  write_obj(path, V, F, TC, "roundtrip.mtl", "image");
  const MeshData d = read_mesh_data(path);
  EXPECT_EQ(d.V.rows(), 3);
  EXPECT_EQ(d.F.rows(), 1);
  EXPECT_NEAR((d.V - V).norm(), 0.0, 1e-12);
  EXPECT_NEAR((d.TC - TC).norm(), 0.0, 1e-12);
  EXPECT_EQ(d.FTC.rows(), 1);
}

TEST(MeshIo, MalformedFilesNameTheFileAndItem) {
  {
    std::ofstream o("bad.off");
    o << "OFF\n3 1 0\n0 0 0\n1 0 zz\n0 1 0\n3 0 1 2\n";
  }
  try {
    read_mesh_data("bad.off");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.off"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("vertex 1"), std::string::npos);
  }
  EXPECT_THROW(read_mesh_data("does_not_exist.off"), IoError);
  {
    std::ofstream o("bad.obj");
    o << "v 0 0 0\nv 1 0 0\nf 1 2\n";
  }
  EXPECT_THROW(read_mesh_data("bad.obj"), IoError);
}
