# The image module: triangulating an image (CGAL), constraints files (JSON),
# image IO (OpenImageIO) and resampling. Every third-party type stays in .cpp files.
find_package(CGAL REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(nlohmann_json REQUIRED)

set(image_sources)
foreach(source constraints.cpp triangulate.cpp image_io.cpp pnm_io.cpp resample.cpp warp_map_io.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    list(APPEND image_sources ${source})
  endif()
endforeach()

if(NOT image_sources)
  return()
endif()

framefield_add_module(image
  SOURCES ${image_sources}
  PUBLIC_DEPS framefield::core
  PRIVATE_DEPS CGAL::CGAL OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json Threads::Threads)

# The 2D pipeline (triangulate -> interpolate -> deform -> resample) shared by
# framewarp and frameview.
if(TARGET framefield_field AND TARGET framefield_deform)
  framefield_add_module(warp
    SOURCES frame_warp.cpp
    PUBLIC_DEPS framefield::image framefield::field framefield::deform
    PRIVATE_DEPS nlohmann_json::nlohmann_json)
endif()
