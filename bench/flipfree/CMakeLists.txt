# The fold-free deformation against the unlimited one over the constraint sets of
# tests/data/flipfree (600 x 400 image domain).
if(TARGET framefield_warp2d)
  add_executable(bench_flipfree bench_flipfree.cpp)
  target_link_libraries(bench_flipfree PRIVATE framefield::warp2d)
  target_compile_definitions(bench_flipfree PRIVATE FRAMEFIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  framefield_warnings(bench_flipfree)
endif()
