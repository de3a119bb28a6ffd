# Sanitizer and fuzzing builds (scripts/test.sh, tests/fuzz/run.sh).
#
# FRAMEFIELD_SANITIZE: sanitizers for every framefield target, apps, tests and the
# OpenImageIO plugin alike, e.g. "address;undefined;float-cast-overflow". Any report
# aborts the process (-fno-sanitize-recover=all), so a test that triggers one fails.
# These are directory-scoped options on purpose: a sanitized build must instrument every
# target it builds, and it is a separate build directory (build-asan, build-fuzz).
set(FRAMEFIELD_SANITIZE "" CACHE STRING
    "Sanitizers for every target (a list: address;undefined;float-cast-overflow)")
if(FRAMEFIELD_SANITIZE)
  list(JOIN FRAMEFIELD_SANITIZE "," _framefield_sanitizers)
  add_compile_options(-fsanitize=${_framefield_sanitizers} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${_framefield_sanitizers})
  message(STATUS "framefield: sanitizers ${_framefield_sanitizers}")
endif()

# FRAMEFIELD_BUILD_FUZZERS: the libFuzzer harnesses of tests/fuzz (clang only). Every
# target gets coverage instrumentation; the harnesses link libFuzzer's main.
option(FRAMEFIELD_BUILD_FUZZERS "Build the libFuzzer harnesses in tests/fuzz (clang)" OFF)
if(FRAMEFIELD_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FRAMEFIELD_BUILD_FUZZERS needs clang (CMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
