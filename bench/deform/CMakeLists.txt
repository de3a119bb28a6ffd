# Deformation benchmark on bumpy_cube (issue 3); needs the field module for the
# interpolated frame field.
if(TARGET framefield_field AND TARGET framefield_deform)
  add_executable(deform_bench deform_bench.cpp)
  target_link_libraries(deform_bench PRIVATE framefield::deform framefield::field)
  target_compile_definitions(deform_bench PRIVATE FRAMEFIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  framefield_warnings(deform_bench)
endif()
