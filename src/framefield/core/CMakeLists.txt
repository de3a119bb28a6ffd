framefield_add_module(core
  SOURCES
    tri_mesh.cpp
    laplacian.cpp
    frame.cpp
    frame_field.cpp
    mesh_parse.cpp
    mesh_read_off.cpp
    mesh_read_obj.cpp
    mesh_read_ply.cpp
    mesh_read.cpp
    mesh_read_options.cpp
    mesh_write.cpp
    topology.cpp
    polygon_triangulation.cpp
    primitives.cpp
    sparse_solver.cpp
    file_io.cpp
    json_error.cpp
    image.cpp
    storage.cpp
  PUBLIC_DEPS Eigen3::Eigen)

# The JSON error locator (json_error.cpp) parses with nlohmann_json (header-only, private).
find_package(nlohmann_json REQUIRED)
target_link_libraries(framefield_core PRIVATE nlohmann_json::nlohmann_json)

find_package(CHOLMOD)
if(CHOLMOD_FOUND)
  target_link_libraries(framefield_core PRIVATE SuiteSparse::CHOLMOD)
  target_compile_definitions(framefield_core PRIVATE FRAMEFIELD_HAVE_CHOLMOD)
endif()
