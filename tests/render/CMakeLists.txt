framefield_add_test(render_test
  SOURCES hatch_uv_test.cpp stroke_texture_test.cpp hatch_shading_test.cpp hatch_test.cpp
    hatch_render_test.cpp deformed_hatch_test.cpp
  LIBS framefield::render)
if(TARGET framefield_imageio)
  # The tests also write their pictures as PNG for a person to look at.
  target_link_libraries(render_test PRIVATE framefield::imageio)
  target_compile_definitions(render_test PRIVATE FRAMEFIELD_HAVE_IMAGEIO)
endif()

# Hatching of the interpolated fields on the shipped meshes (needs the field module).
if(TARGET framefield_field)
  framefield_add_test(render_mesh_test
    SOURCES hatch_families_test.cpp
    LIBS framefield::render framefield::field)
endif()
