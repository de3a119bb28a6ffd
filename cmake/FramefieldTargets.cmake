# Helpers shared by every framefield target.

# Warnings for our own targets only (never global flags).
function(framefield_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-deprecated-copy)
endfunction()

# framefield_add_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Defines the library framefield_<name> with the alias framefield::<name>.
function(framefield_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(framefield_${name} STATIC ${ARG_SOURCES})
  add_library(framefield::${name} ALIAS framefield_${name})
  target_include_directories(framefield_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(framefield_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(framefield_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  framefield_warnings(framefield_${name})
endfunction()

# framefield_add_test(<name> SOURCES ... LIBS ... [TIMEOUT seconds])
# One GoogleTest executable; each TEST() becomes its own ctest entry. TIMEOUT
# (ctest's default otherwise) turns a hang into a failure, e.g. for hostile inputs.
function(framefield_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_compile_definitions(${name} PRIVATE
    FRAMEFIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FRAMEFIELD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  framefield_warnings(${name})
  set(properties)
  if(ARG_TIMEOUT)
    set(properties PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests ${properties})
endfunction()
