# The paper's Table 1 columns (faces, E_d, interpolation and deformation seconds)
# for the bundled meshes.
if(TARGET framefield_field AND TARGET framefield_deform)
  add_executable(bench_table1 bench_table1.cpp)
  target_link_libraries(bench_table1 PRIVATE framefield::field framefield::deform)
  target_compile_definitions(bench_table1 PRIVATE FRAMEFIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  framefield_warnings(bench_table1)
endif()
