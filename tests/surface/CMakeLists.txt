find_package(nlohmann_json 3 REQUIRED)

framefield_add_test(surface_test
  SOURCES surface_pipeline_test.cpp
  LIBS framefield::surface nlohmann_json::nlohmann_json)

# The quad metrics on hand-computed cases, and the remeshing stages on bumpy_cube.
framefield_add_test(quad_metrics_test
  SOURCES quad_metrics_test.cpp
  LIBS framefield::surface)
framefield_add_test(surface_remesh_test
  SOURCES surface_remesh_test.cpp
  LIBS framefield::surface
  TIMEOUT 600)
