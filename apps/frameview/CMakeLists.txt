# frameview: the interactive 2D viewer (GLFW + OpenGL 3.3 core + Dear ImGui). Built only
# where those are installed (scripts/setup.sh installs them from Debian packages).
if(NOT TARGET framefield_warp2d OR NOT TARGET framefield_render OR NOT TARGET framefield_imageio)
  message(STATUS "frameview: skipped (needs the warp2d, render and imageio modules)")
  return()
endif()
find_package(glfw3 3.3 QUIET)
find_package(OpenGL QUIET COMPONENTS OpenGL)
find_package(Freetype QUIET)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  # Debian's imgui.pc brings stb (its font rasteriser) along.
  pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
endif()
find_path(IMGUI_BACKENDS_DIR imgui_impl_opengl3.h PATH_SUFFIXES imgui/backends)
if(NOT glfw3_FOUND OR NOT OpenGL_FOUND OR NOT IMGUI_FOUND OR NOT IMGUI_BACKENDS_DIR)
  message(STATUS "frameview: skipped (needs libglfw3-dev, libimgui-dev and OpenGL)")
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(frameview main.cpp app.cpp app_script.cpp panel.cpp editor.cpp gl_view.cpp
  open_dialog.cpp script.cpp)
target_include_directories(frameview PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/../common ${IMGUI_BACKENDS_DIR})
target_link_libraries(frameview PRIVATE framefield::warp2d framefield::render framefield::imageio CLI11::CLI11
  nlohmann_json::nlohmann_json PkgConfig::IMGUI glfw OpenGL::GL ${CMAKE_DL_LIBS})
if(Freetype_FOUND)
  target_link_libraries(frameview PRIVATE Freetype::Freetype)
endif()
target_compile_definitions(frameview PRIVATE FRAMEFIELD_VERSION="${PROJECT_VERSION}")
framefield_warnings(frameview)
