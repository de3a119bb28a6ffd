# The surface module: the surface pipeline of framequad (interpolate -> deform -> pictures,
# the quad stages to come), its solution, its output files and --stats.
find_package(nlohmann_json 3 REQUIRED)

framefield_add_module(surface
  SOURCES
    surface_pipeline.cpp
    surface_outputs.cpp
    surface_remesh.cpp
    constraint_margin.cpp
    remesh_options.cpp
    quad_metrics.cpp
    surface_distance.cpp
    quad_render.cpp
  PUBLIC_DEPS framefield::core framefield::field framefield::deform framefield::render
    framefield::param framefield::quad
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
