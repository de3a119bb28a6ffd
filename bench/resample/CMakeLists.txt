# Resampling benchmark: framefield's warp (rasterise + sample) against OpenCV's bilinear remap on
# the same map. Debian's libopencv-*-dev ship no CMake config, so the two libraries are found
# directly; without them (or without the warp2d and imageio modules) the benchmark is skipped.
if(NOT TARGET framefield::warp2d OR NOT TARGET framefield::imageio)
  message(STATUS "bench/resample: the warp2d or imageio module is not built, skipping resample_bench")
  return()
endif()
find_path(FRAMEFIELD_OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4)
find_library(FRAMEFIELD_OPENCV_CORE_LIBRARY opencv_core)
find_library(FRAMEFIELD_OPENCV_IMGPROC_LIBRARY opencv_imgproc)
if(NOT FRAMEFIELD_OPENCV_INCLUDE_DIR OR NOT FRAMEFIELD_OPENCV_CORE_LIBRARY
   OR NOT FRAMEFIELD_OPENCV_IMGPROC_LIBRARY)
  message(STATUS "bench/resample: OpenCV core/imgproc not found, skipping resample_bench")
  return()
endif()
add_executable(resample_bench resample_bench.cpp)
target_include_directories(resample_bench SYSTEM PRIVATE ${FRAMEFIELD_OPENCV_INCLUDE_DIR})
target_link_libraries(resample_bench PRIVATE framefield::warp2d framefield::imageio
  ${FRAMEFIELD_OPENCV_IMGPROC_LIBRARY} ${FRAMEFIELD_OPENCV_CORE_LIBRARY} Threads::Threads)
framefield_warnings(resample_bench)
