find_package(nlohmann_json REQUIRED)

if(TARGET framewarp)
  framefield_add_test(framewarp_test
    SOURCES framewarp_test.cpp
    LIBS framefield::warp2d framefield::imageio nlohmann_json::nlohmann_json)
  add_dependencies(framewarp_test framewarp)
  # Its outputs and inputs: checked before solving, all or none written, hostile images.
  framefield_add_test(framewarp_outputs_test
    SOURCES framewarp_outputs_test.cpp
    LIBS framefield::warp2d framefield::imageio)
  add_dependencies(framewarp_outputs_test framewarp)

  # Border modes, reported figures and hostile files; the timeout is a hang
  # detector (the hostile files ran for minutes before), not a performance test.
  framefield_add_test(framewarp_border_test
    SOURCES framewarp_border_test.cpp
    LIBS framefield::warp2d framefield::imageio nlohmann_json::nlohmann_json
    TIMEOUT 120)
  add_dependencies(framewarp_border_test framewarp)

  # Many images at once, and the cluster scripts of scripts/.
  framefield_add_test(framewarp_batch_test
    SOURCES framewarp_batch_test.cpp
    LIBS framefield::imageio
    TIMEOUT 300)
  add_dependencies(framewarp_batch_test framewarp)

  # Planar meshes as input: the mesh kept, its format, clean refusals.
  framefield_add_test(framewarp_mesh_test
    SOURCES framewarp_mesh_test.cpp
    LIBS framefield::warp2d framefield::imageio nlohmann_json::nlohmann_json
    TIMEOUT 120)
  add_dependencies(framewarp_mesh_test framewarp)
endif()

if(TARGET framequad)
  framefield_add_test(framequad_test
    SOURCES framequad_test.cpp
    LIBS framefield::core nlohmann_json::nlohmann_json)
  add_dependencies(framequad_test framequad)
  # Its pictures go through the image codecs (the format follows the name).
  framefield_add_test(framequad_outputs_test SOURCES framequad_outputs_test.cpp)
  add_dependencies(framequad_outputs_test framequad)
  # The quad remeshing end to end (several bumpy_cube runs; the timeout is a hang detector).
  framefield_add_test(framequad_remesh_test
    SOURCES framequad_remesh_test.cpp
    LIBS framefield::core nlohmann_json::nlohmann_json
    TIMEOUT 900)
  add_dependencies(framequad_remesh_test framequad)
  # An open surface and a scale ratio of 10 (a camelhead and a bumpy_cube run).
  framefield_add_test(framequad_open_scale_test
    SOURCES framequad_open_scale_test.cpp
    LIBS framefield::core nlohmann_json::nlohmann_json
    TIMEOUT 900)
  add_dependencies(framequad_open_scale_test framequad)
endif()

# The live-editing object behind frameview (warp2d/live_warp.h); no window needed.
if(TARGET framefield_warp2d)
  framefield_add_test(frameview_live_test
    SOURCES frameview_live_test.cpp
    LIBS framefield::warp2d
    TIMEOUT 300)
endif()

if(TARGET frameview)
  # The window under a private Xvfb (skipped where none can be started); the timeout is
  # a hang detector, not a performance test.
  framefield_add_test(frameview_test
    SOURCES frameview_test.cpp
    LIBS framefield::warp2d framefield::imageio
    TIMEOUT 600)
  add_dependencies(frameview_test frameview framewarp)
  framefield_add_test(frameview_regions_test
    SOURCES frameview_regions_test.cpp
    LIBS framefield::warp2d framefield::imageio
    TIMEOUT 600)
  add_dependencies(frameview_regions_test frameview)
  framefield_add_test(frameview_overlay_test
    SOURCES frameview_overlay_test.cpp
    LIBS framefield::warp2d framefield::imageio
    TIMEOUT 600)
  add_dependencies(frameview_overlay_test frameview)
endif()

# The options' ranges (each options struct's validate()) refused by the command lines
# with the message naming the user's flag.
if(TARGET framewarp AND TARGET framequad)
  framefield_add_test(app_option_flags_test SOURCES app_option_flags_test.cpp)
  add_dependencies(app_option_flags_test framewarp framequad)
endif()
