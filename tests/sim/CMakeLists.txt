pointing_add_test(sim_test SOURCES simulator_test.cpp renderer_test.cpp scenario_test.cpp
  ceiling_test.cpp
  LIBS pointing::sim pointing::dataset pointing::capture pointing::common ${OpenCV_LIBS})
# The 12-subject corpus (about 110,000 frames): skipped in the sanitizer run.
pointing_add_test(sim_corpus_test SOURCES corpus_test.cpp
  LIBS pointing::sim pointing::dataset LABELS slow)
