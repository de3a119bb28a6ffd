framefield_add_test(core_test
  SOURCES tri_mesh_test.cpp frame_test.cpp laplacian_test.cpp mesh_io_test.cpp spd_solver_test.cpp
    polygon_triangulation_test.cpp topology_test.cpp file_io_test.cpp
  LIBS framefield::core)

# The validate() of the options structs of every module, and the library calling it.
if(TARGET framefield_warp2d)
  framefield_add_test(options_test SOURCES options_test.cpp LIBS framefield::warp2d)
endif()

# The same for the render, constraint-source, reader, parametrisation, extraction and
# remeshing options.
if(TARGET framefield_surface AND TARGET framefield_imageio)
  framefield_add_test(stage_options_test SOURCES stage_options_test.cpp
    LIBS framefield::surface framefield::imageio)
endif()
