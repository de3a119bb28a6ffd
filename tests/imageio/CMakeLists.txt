if(NOT TARGET framefield_imageio)
  return()
endif()

# Image IO (imageio/image_io.h): round trips, hostile and damaged files, pixel limits,
# orientation, colour profiles and encodings, warp maps.
framefield_add_test(imageio_test
  SOURCES image_io_test.cpp image_limits_test.cpp image_colour_test.cpp
  LIBS framefield::imageio)

# The built-in PNG and JPEG codecs against the general reader (libpng writes the variants).
find_package(PNG REQUIRED)
framefield_add_test(imageio_builtin_codecs_test
  SOURCES builtin_codecs_test.cpp
  LIBS framefield::imageio PNG::PNG)

# A PNG or JPEG job never loads the OpenImageIO plugin.
framefield_add_test(imageio_startup_test
  SOURCES startup_test.cpp
  LIBS framefield::imageio)
