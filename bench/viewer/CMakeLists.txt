if(NOT TARGET framefield_warp2d OR NOT TARGET framefield_imageio)
  return()
endif()
find_package(nlohmann_json REQUIRED)
add_executable(bench_viewer bench_viewer.cpp)
# The scene it shares with tests/apps/frameview_live_test.cpp.
target_include_directories(bench_viewer PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
target_link_libraries(bench_viewer PRIVATE framefield::warp2d framefield::imageio
  nlohmann_json::nlohmann_json)
target_compile_definitions(bench_viewer PRIVATE FRAMEFIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FRAMEFIELD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
if(TARGET frameview)
  add_dependencies(bench_viewer frameview)
endif()
framefield_warnings(bench_viewer)
