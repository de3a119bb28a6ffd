framefield_add_test(render_test
  SOURCES hatch_uv_test.cpp stroke_texture_test.cpp hatch_test.cpp hatch_render_test.cpp
  LIBS framefield::render)
