if(NOT TARGET framefield_warp2d)
  return()
endif()

# Constraints file and image triangulation (warp2d/constraints.h, warp2d/triangulate.h), and
# the malformed-JSON errors shared with the surface constraints (core/json_error.h).
framefield_add_test(warp2d_constraints_test
  SOURCES constraints_test.cpp triangulate_test.cpp json_errors_test.cpp
  LIBS framefield::warp2d)

# Rasterising and resampling a warp (warp2d/resample.h).
framefield_add_test(warp2d_resample_test
  SOURCES resample_test.cpp
  LIBS framefield::warp2d)
if(TARGET framefield_imageio)
  # The warp map's round trip through an OpenEXR file needs the codecs.
  target_link_libraries(warp2d_resample_test PRIVATE framefield::imageio)
  target_compile_definitions(warp2d_resample_test PRIVATE FRAMEFIELD_HAVE_IMAGEIO)
endif()

# The fold-free deformation over the constraint sets of tests/data/flipfree.
framefield_add_test(warp_fold_free_test
  SOURCES fold_free_warp_test.cpp
  LIBS framefield::warp2d)

# Hostile constraint files and the near-linear region geometry. The timeout is a
# hang detector (these inputs ran for minutes before), not a performance test.
framefield_add_test(warp2d_constraint_limits_test
  SOURCES constraints_limits_test.cpp
  LIBS framefield::warp2d
  TIMEOUT 60)

# The 2D pipeline: border modes, per-constraint figures, warnings, stage reports.
framefield_add_test(warp2d_frame_warp_test
  SOURCES frame_warp_test.cpp
  LIBS framefield::warp2d
  TIMEOUT 120)

# The warp of a user's planar mesh: the mesh kept, pins snapped, clean refusals.
framefield_add_test(warp2d_mesh_warp_test
  SOURCES mesh_warp_test.cpp
  LIBS framefield::warp2d
  TIMEOUT 120)

# Drawing a warped planar mesh textured by its vt.
framefield_add_test(warp2d_mesh_texture_test
  SOURCES mesh_texture_test.cpp
  LIBS framefield::warp2d
  TIMEOUT 120)
