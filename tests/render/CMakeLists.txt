framefield_add_test(render_test
  SOURCES hatch_uv_test.cpp stroke_texture_test.cpp hatch_shading_test.cpp hatch_test.cpp
    hatch_render_test.cpp
  LIBS framefield::render)

# Hatching of the interpolated fields on the shipped meshes (needs the field module).
if(TARGET framefield_field)
  framefield_add_test(render_mesh_test
    SOURCES hatch_families_test.cpp
    LIBS framefield::render framefield::field)
endif()
