framefield_add_test(quad_test
  SOURCES extract_quads_test.cpp extract_quads_errors_test.cpp quad_mesh_test.cpp
    quad_test_util.cpp
  LIBS framefield::quad
  TIMEOUT 120)
