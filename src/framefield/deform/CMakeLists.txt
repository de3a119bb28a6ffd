framefield_add_module(deform
  SOURCES
    frame_deformer.cpp
    deform_options.cpp
    anderson.cpp
    barrier.cpp
    injectivity.cpp
    lbfgs.cpp
  PUBLIC_DEPS framefield::core)
