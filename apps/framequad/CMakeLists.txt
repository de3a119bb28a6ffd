if(NOT TARGET framefield_field OR NOT TARGET framefield_deform OR NOT TARGET framefield_render
   OR NOT TARGET framefield_imageio)
  message(STATUS "framequad: skipped (needs the field, deform, render and imageio modules)")
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(framequad main.cpp)
target_link_libraries(framequad PRIVATE framefield::field framefield::deform framefield::render
  framefield::imageio CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(framequad PRIVATE FRAMEFIELD_VERSION="${PROJECT_VERSION}")
target_include_directories(framequad PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
framefield_warnings(framequad)
