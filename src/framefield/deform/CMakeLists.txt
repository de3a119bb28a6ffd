framefield_add_module(deform
  SOURCES
    frame_deformer.cpp
    system_assembly.cpp
    local_global.cpp
    fold_free_energy.cpp
    fold_free_solve.cpp
    line_search.cpp
    rotation_fit.cpp
    deform_checks.cpp
    deformation_measures.cpp
    deformed_field.cpp
    deform_options.cpp
    anderson.cpp
    barrier.cpp
    injectivity.cpp
    lbfgs.cpp
  PUBLIC_DEPS framefield::core)
