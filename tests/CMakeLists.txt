find_package(GTest REQUIRED)
include(GoogleTest)

foreach(module core field deform render surface param quad warp2d imageio apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
