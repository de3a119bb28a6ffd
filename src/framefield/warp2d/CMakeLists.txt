# The warp2d module: the 2D frame-field warp. Constraints files (JSON) and their region
# geometry, triangulating the image domain (CGAL), rasterising and resampling a warp, and
# the pipeline (triangulate -> interpolate -> deform -> resample) that framewarp and the
# viewer call. It reads and writes no files but constraints files: image codecs live in
# imageio. Every third-party type stays in .cpp files.
find_package(CGAL REQUIRED)
find_package(nlohmann_json REQUIRED)

framefield_add_module(warp2d
  SOURCES constraints.cpp region_geometry.cpp triangulate.cpp resample.cpp frame_warp.cpp
          mesh_warp.cpp
  PUBLIC_DEPS framefield::core framefield::field framefield::deform
  PRIVATE_DEPS CGAL::CGAL nlohmann_json::nlohmann_json Threads::Threads)
