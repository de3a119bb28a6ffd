find_package(nlohmann_json 3 REQUIRED)

framefield_add_module(field
  SOURCES
    frame_field_interpolation.cpp
    interpolation_options.cpp
    singularities.cpp
    constraint_sources.cpp
  PUBLIC_DEPS framefield::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
