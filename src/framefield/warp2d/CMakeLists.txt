# The warp2d module: the 2D frame-field warp. Constraints files (JSON) and their region
# geometry, triangulating the image domain (CGAL), rasterising and resampling a warp, and
# the pipeline (triangulate -> interpolate -> deform -> resample) that framewarp and the
# viewer call. It reads and writes no files but constraints files: image codecs live in
# imageio. Every third-party type stays in .cpp files.
find_package(CGAL REQUIRED)
find_package(nlohmann_json REQUIRED)

framefield_add_module(warp2d
  SOURCES constraint_items.cpp constraints_json_read.cpp constraints_json_write.cpp
    constraint_assignment.cpp region_geometry.cpp triangulate.cpp warp_setup.cpp
    outline_coverage.cpp warp_raster.cpp warp_image.cpp apply_warp_map.cpp frame_warp.cpp
    warp_options.cpp live_warp.cpp mesh_warp.cpp mesh_warp_io.cpp
    mesh_texture.cpp accuracy_rounds.cpp
  PUBLIC_DEPS framefield::core framefield::field framefield::deform
  PRIVATE_DEPS CGAL::CGAL nlohmann_json::nlohmann_json Threads::Threads)
