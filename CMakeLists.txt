cmake_minimum_required(VERSION 3.20)
project(framefield VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(FRAMEFIELD_BUILD_IMAGE "Build the image module (CGAL, OpenImageIO) and framewarp" ON)
option(FRAMEFIELD_BUILD_APPS "Build the command-line apps" ON)
option(FRAMEFIELD_BUILD_TESTS "Build the test suite" ON)
option(FRAMEFIELD_BUILD_BENCH "Build the benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FramefieldTargets)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

add_subdirectory(src/framefield)
if(FRAMEFIELD_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(FRAMEFIELD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(examples)
if(FRAMEFIELD_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# cmake --install build --prefix DIR: the apps in DIR/bin, the image plugin in DIR/lib
# (image_io.cpp looks for it beside the program and in ../lib from it).
include(GNUInstallDirs)
foreach(app framewarp framequad)
  if(TARGET ${app})
    install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
if(TARGET framefield_oiio)
  install(TARGETS framefield_oiio LIBRARY DESTINATION lib)
endif()
