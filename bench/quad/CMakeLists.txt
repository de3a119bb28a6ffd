# Quad extraction timings on a synthetic map of about 100k triangles (issue 8 §4).
if(TARGET framefield_quad)
  add_executable(quad_bench quad_bench.cpp)
  target_link_libraries(quad_bench PRIVATE framefield::quad)
  framefield_warnings(quad_bench)
endif()
