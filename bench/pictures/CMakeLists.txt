# Cross-hatching pictures of the README (paper §4): the input field and the deformed
# mesh with its near-cross field, for bumpy_cube and hand. Needs the field and deform
# modules for the interpolated field and the deformation.
if(TARGET framefield_field AND TARGET framefield_deform AND TARGET framefield_render
   AND TARGET framefield_imageio)
  add_executable(hatch_pictures hatch_pictures.cpp)
  target_link_libraries(hatch_pictures PRIVATE framefield::render framefield::deform
                                               framefield::field framefield::imageio)
  target_compile_definitions(hatch_pictures PRIVATE FRAMEFIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  framefield_warnings(hatch_pictures)
endif()
