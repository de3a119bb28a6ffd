framefield_add_module(param
  SOURCES
    cut_graph.cpp
    seamless_system.cpp
    integer_rounding.cpp
    integer_grid_map.cpp
    integer_grid_options.cpp
    uv_untangle.cpp
  PUBLIC_DEPS framefield::core)
