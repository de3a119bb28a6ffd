framefield_add_test(field_test
  SOURCES
    frame_field_interpolation_test.cpp
    singularities_test.cpp
    constraint_sources_test.cpp
    curvature_field_test.cpp
    deformed_cross_field_test.cpp
    frame_field_interpolator_test.cpp
  LIBS framefield::field framefield::deform)

# The larger real meshes (scans of 70k-100k faces) are not copied into the repository; the
# tests that need them read the project's shared data set and skip, naming the directory,
# when it is not there.
set(FRAMEFIELD_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "The shared data set (meshes/*.off) read by the tests on large real meshes")
target_compile_definitions(field_test PRIVATE
  FRAMEFIELD_SHARED_DATA_DIR="${FRAMEFIELD_SHARED_DATA_DIR}")
