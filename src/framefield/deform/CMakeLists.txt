framefield_add_module(deform
  SOURCES
    frame_deformer.cpp
    anderson.cpp
  PUBLIC_DEPS framefield::core)
