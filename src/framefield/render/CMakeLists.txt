# The render module: cross-hatching of frame fields (paper §4) over images and on
# surfaces, with a small CPU rasteriser, and the hatching of a deformed field (which
# carries the field with deform's deformed_frame_field). It returns images; imageio
# writes them.

framefield_add_module(render
  SOURCES
    hatch_uv.cpp
    render_options.cpp
    stroke_texture.cpp
    hatch_shading.cpp
    hatch.cpp
    hatch_render.cpp
    deformed_hatch.cpp
  PUBLIC_DEPS framefield::core
  PRIVATE_DEPS framefield::deform Threads::Threads)
