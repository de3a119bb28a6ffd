# libFuzzer harnesses, one executable each in <build>/fuzz. Built with
# -DFRAMEFIELD_BUILD_FUZZERS=ON and clang; tests/fuzz/run.sh builds and runs them.

function(framefield_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;DEFINES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINES})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  framefield_warnings(${name})
endfunction()

foreach(format obj off ply)
  framefield_add_fuzzer(fuzz_mesh_${format} SOURCES mesh_reader_fuzzer.cpp
    LIBS framefield::core DEFINES FUZZ_EXTENSION=".${format}")
endforeach()
framefield_add_fuzzer(fuzz_constraints_3d_text SOURCES constraints_3d_fuzzer.cpp
  LIBS framefield::field DEFINES FUZZ_TEXT=1)
framefield_add_fuzzer(fuzz_constraints_3d_json SOURCES constraints_3d_fuzzer.cpp
  LIBS framefield::field DEFINES FUZZ_TEXT=0)
# The image harnesses build only the readers they test (the constraints reader, pnm_io.cpp and
# image_io.cpp, which loads the OpenImageIO plugin), not the whole warp2d module: its
# resampler and triangulation need not compile with the fuzzing compiler.
if(TARGET framefield_oiio)
  set(warp2d_src ${PROJECT_SOURCE_DIR}/src/framefield/warp2d)
  set(imageio_src ${PROJECT_SOURCE_DIR}/src/framefield/imageio)
  find_package(nlohmann_json REQUIRED)
  add_library(framefield_fuzz_readers STATIC
    ${warp2d_src}/constraints_json_read.cpp ${warp2d_src}/constraints_json_write.cpp
    ${warp2d_src}/constraint_items.cpp ${warp2d_src}/region_geometry.cpp
    ${imageio_src}/pnm_io.cpp ${imageio_src}/image_io.cpp)
  target_link_libraries(framefield_fuzz_readers PUBLIC framefield::core
    PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
  target_compile_definitions(framefield_fuzz_readers PRIVATE
    FRAMEFIELD_PLUGIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(framefield_fuzz_readers framefield_oiio)
  framefield_add_fuzzer(fuzz_constraints_2d SOURCES constraints_2d_fuzzer.cpp
    LIBS framefield_fuzz_readers)
  framefield_add_fuzzer(fuzz_pnm SOURCES pnm_fuzzer.cpp LIBS framefield_fuzz_readers)
  framefield_add_fuzzer(fuzz_warp_map SOURCES warp_map_fuzzer.cpp LIBS framefield_fuzz_readers)
endif()
