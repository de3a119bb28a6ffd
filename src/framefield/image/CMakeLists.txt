# The image module: triangulating an image (CGAL), constraints files (JSON),
# image IO (OpenImageIO) and resampling. Every third-party type stays in .cpp files.
find_package(CGAL REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(nlohmann_json REQUIRED)

framefield_add_module(image
  SOURCES constraints.cpp region_geometry.cpp triangulate.cpp image_io.cpp pnm_io.cpp resample.cpp
  PUBLIC_DEPS framefield::core
  PRIVATE_DEPS CGAL::CGAL nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})

# Every format but binary PNM goes through OpenImageIO, built as a plugin that
# image_io.cpp loads on first use (see oiio_codec.h): OpenImageIO's dependencies
# cost about 0.35 s of start-up per process. It lands beside the apps.
add_library(framefield_oiio MODULE oiio_codec.cpp oiio_image_io.cpp oiio_warp_map_io.cpp)
target_link_libraries(framefield_oiio PRIVATE framefield::core OpenImageIO::OpenImageIO)
set_target_properties(framefield_oiio PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
  CXX_VISIBILITY_PRESET hidden)
framefield_warnings(framefield_oiio)
add_dependencies(framefield_image framefield_oiio)
target_compile_definitions(framefield_image PRIVATE
  FRAMEFIELD_PLUGIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

# The 2D pipeline (triangulate -> interpolate -> deform -> resample) shared by
# framewarp and frameview.
if(TARGET framefield_field AND TARGET framefield_deform)
  framefield_add_module(warp
    SOURCES frame_warp.cpp
    PUBLIC_DEPS framefield::image framefield::field framefield::deform
    PRIVATE_DEPS nlohmann_json::nlohmann_json)
endif()
