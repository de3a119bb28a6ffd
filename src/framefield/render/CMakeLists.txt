# The render module: cross-hatching of frame fields (paper §4) over images and on
# surfaces, with a small CPU rasteriser. libpng stays inside png_io.cpp.
find_package(PNG REQUIRED)

framefield_add_module(render
  SOURCES
    hatch_uv.cpp
    stroke_texture.cpp
    hatch_shading.cpp
    hatch.cpp
    hatch_render.cpp
    png_io.cpp
  PUBLIC_DEPS framefield::core
  PRIVATE_DEPS PNG::PNG Threads::Threads)
