# The imageio module: the image codecs. Binary PGM/PPM, PNG (libpng) and JPEG (libjpeg)
# are read and written here directly; every other format goes through OpenImageIO, built as a plugin
# that image_io.cpp loads on first use (see oiio_codec.h): OpenImageIO's dependencies
# cost about 0.35 s of start-up per process. The plugin lands beside the apps.
find_package(OpenImageIO REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)

framefield_add_module(imageio
  SOURCES image_io.cpp image_read_options.cpp pixel_ops.cpp pnm_io.cpp png_io.cpp jpeg_io.cpp
  PUBLIC_DEPS framefield::core
  PRIVATE_DEPS PNG::PNG JPEG::JPEG ${CMAKE_DL_LIBS})

add_library(framefield_oiio MODULE oiio_codec.cpp oiio_image_io.cpp oiio_warp_map_io.cpp
  pixel_ops.cpp)
target_link_libraries(framefield_oiio PRIVATE framefield::core OpenImageIO::OpenImageIO)
set_target_properties(framefield_oiio PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
  CXX_VISIBILITY_PRESET hidden)
framefield_warnings(framefield_oiio)
add_dependencies(framefield_imageio framefield_oiio)
target_compile_definitions(framefield_imageio PRIVATE
  FRAMEFIELD_PLUGIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
