find_package(GTest REQUIRED)
include(GoogleTest)

foreach(module core field deform render image param quad apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
