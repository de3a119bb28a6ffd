# Quad extraction from integer-grid maps (issue 8 §4-§5, docs/quad_extraction.md).
framefield_add_module(quad
  SOURCES
    grid_map.cpp
    grid_trace.cpp
    grid_graph.cpp
    extract_quads.cpp
    extraction_options.cpp
    quad_mesh.cpp
  PUBLIC_DEPS framefield::core)
