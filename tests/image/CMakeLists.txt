if(NOT TARGET framefield_image)
  return()
endif()

# Constraints file and image triangulation (image/constraints.h, image/triangulate.h).
framefield_add_test(image_constraints_test
  SOURCES constraints_test.cpp triangulate_test.cpp
  LIBS framefield::image)

# Image IO and resampling (image/image_io.h, image/resample.h): round trips, hostile and
# damaged files, orientation, colour profiles and encodings.
framefield_add_test(image_resample_test
  SOURCES image_io_test.cpp image_limits_test.cpp image_colour_test.cpp resample_test.cpp
  LIBS framefield::image)

# The fold-free deformation over the constraint sets of tests/data/flipfree.
if(TARGET framefield_warp)
  framefield_add_test(warp_fold_free_test
    SOURCES fold_free_warp_test.cpp
    LIBS framefield::warp)
endif()

# Hostile constraint files and the near-linear region geometry. The timeout is a
# hang detector (these inputs ran for minutes before), not a performance test.
framefield_add_test(image_constraint_limits_test
  SOURCES constraints_limits_test.cpp
  LIBS framefield::image
  TIMEOUT 60)

# The 2D pipeline: border modes, per-constraint figures, warnings, stage reports.
if(TARGET framefield_warp)
  framefield_add_test(image_frame_warp_test
    SOURCES frame_warp_test.cpp
    LIBS framefield::warp
    TIMEOUT 120)
endif()
