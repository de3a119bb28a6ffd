# Integer-grid parametrisation timings (bumpy_cube with its constraints' cross field and
# larger shared meshes), against a re-factoring greedy rounding measured in the same run.
if(TARGET framefield_param AND TARGET framefield_field)
  add_executable(bench_param bench_param.cpp)
  target_link_libraries(bench_param PRIVATE framefield::param framefield::field)
  target_compile_definitions(bench_param PRIVATE FRAMEFIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  framefield_warnings(bench_param)
endif()
