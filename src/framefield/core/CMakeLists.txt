framefield_add_module(core
  SOURCES
    tri_mesh.cpp
    laplacian.cpp
    frame.cpp
    frame_field.cpp
    mesh_io.cpp
    primitives.cpp
  PUBLIC_DEPS Eigen3::Eigen)
