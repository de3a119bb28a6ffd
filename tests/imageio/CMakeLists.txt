if(NOT TARGET framefield_imageio)
  return()
endif()

# Image IO (imageio/image_io.h): round trips, hostile and damaged files, pixel limits,
# orientation, colour profiles and encodings, warp maps.
framefield_add_test(imageio_test
  SOURCES image_io_test.cpp image_limits_test.cpp image_colour_test.cpp
  LIBS framefield::imageio)
