find_package(nlohmann_json 3 REQUIRED)

framefield_add_test(surface_test
  SOURCES surface_pipeline_test.cpp
  LIBS framefield::surface nlohmann_json::nlohmann_json)

# The quad metrics on hand-computed cases, and the remeshing stages on bumpy_cube.
framefield_add_test(quad_metrics_test
  SOURCES quad_metrics_test.cpp
  LIBS framefield::surface)
framefield_add_test(constraint_margin_test
  SOURCES constraint_margin_test.cpp
  LIBS framefield::surface)
framefield_add_test(surface_remesh_test
  SOURCES surface_remesh_test.cpp
  LIBS framefield::surface
  TIMEOUT 600)

# Fold-free curvature-field deformations on shared meshes the paper's iteration folds
# (skipped when the shared data set is absent).
set(FRAMEFIELD_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "The shared data set (meshes/*.off) read by the tests on large real meshes")
framefield_add_test(surface_folds_test
  SOURCES surface_folds_test.cpp
  LIBS framefield::surface)
target_compile_definitions(surface_folds_test PRIVATE
  FRAMEFIELD_SHARED_DATA_DIR="${FRAMEFIELD_SHARED_DATA_DIR}")
