if(TARGET framefield_warp2d AND TARGET framefield_imageio)
  add_executable(library_example library_example.cpp)
  target_link_libraries(library_example PRIVATE framefield::warp2d framefield::imageio)
  framefield_warnings(library_example)
  if(FRAMEFIELD_BUILD_TESTS)
    add_test(NAME LibraryExample COMMAND library_example ${PROJECT_SOURCE_DIR}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  endif()
endif()
