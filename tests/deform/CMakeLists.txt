framefield_add_test(deform_test
  SOURCES frame_deformer_test.cpp frame_deformer_resolve_test.cpp anderson_test.cpp barrier_test.cpp
    fold_repair_test.cpp
  LIBS framefield::deform)
