# framewarp's --hatch pictures on an upscaled photo, against the warp and against
# per-pixel shading in the same run.
if(NOT TARGET framefield_warp2d OR NOT TARGET framefield_render OR NOT TARGET framefield_imageio)
  return()
endif()
add_executable(bench_hatch bench_hatch.cpp)
target_link_libraries(bench_hatch PRIVATE framefield::warp2d framefield::render framefield::imageio)
target_compile_definitions(bench_hatch PRIVATE FRAMEFIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
framefield_warnings(bench_hatch)
