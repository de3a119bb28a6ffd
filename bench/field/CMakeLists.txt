# Frame-field interpolation timings in the style of the paper's Table 1, with the old
# direct 3n x 3n formulation as baseline on bumpy_cube.
if(TARGET framefield_field)
  add_executable(bench_field bench_field.cpp)
  target_link_libraries(bench_field PRIVATE framefield::field)
  target_compile_definitions(bench_field PRIVATE FRAMEFIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The baseline reproduces the old SpdSolver backend (CHOLMOD supernodal) when it can.
  find_package(CHOLMOD QUIET)
  if(CHOLMOD_FOUND)
    target_link_libraries(bench_field PRIVATE SuiteSparse::CHOLMOD)
    target_compile_definitions(bench_field PRIVATE FRAMEFIELD_HAVE_CHOLMOD)
  endif()
  framefield_warnings(bench_field)
endif()

# Curvature fields before/after (issue 8 §1): singular vertices and times, same process.
if(TARGET framefield_field)
  add_executable(bench_curvature_field bench_curvature_field.cpp)
  target_link_libraries(bench_curvature_field PRIVATE framefield::field)
  set(FRAMEFIELD_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
      "The shared data set (meshes/*.off) read by the tests on large real meshes")
  target_compile_definitions(bench_curvature_field PRIVATE
    FRAMEFIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FRAMEFIELD_SHARED_DATA_DIR="${FRAMEFIELD_SHARED_DATA_DIR}")
  framefield_warnings(bench_curvature_field)
endif()
