find_package(nlohmann_json 3 REQUIRED)

framefield_add_module(field
  SOURCES
    frame_field_interpolation.cpp
    frame_field_interpolation_moving.cpp
    detail/face_systems.cpp
    interpolation_options.cpp
    source_options.cpp
    singularities.cpp
    constraint_sources.cpp
    curvature_field.cpp
    deformed_cross_field.cpp
  PUBLIC_DEPS framefield::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json Threads::Threads)
