framefield_add_test(param_test
  SOURCES
    cut_graph_test.cpp
    integer_rounding_test.cpp
    integer_grid_map_test.cpp
    uv_untangle_test.cpp
    boundary_alignment_test.cpp
  LIBS framefield::param framefield::field
  TIMEOUT 120)
