find_package(nlohmann_json 3 REQUIRED)

framefield_add_test(surface_test
  SOURCES surface_pipeline_test.cpp
  LIBS framefield::surface nlohmann_json::nlohmann_json)
