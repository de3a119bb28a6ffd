framefield_add_test(field_test
  SOURCES
    frame_field_interpolation_test.cpp
    singularities_test.cpp
    constraint_sources_test.cpp
  LIBS framefield::field)
