if(NOT TARGET framewarp)
  return()
endif()
find_package(nlohmann_json REQUIRED)
framefield_add_test(framewarp_test
  SOURCES framewarp_test.cpp
  LIBS framefield::image nlohmann_json::nlohmann_json)
add_dependencies(framewarp_test framewarp)
