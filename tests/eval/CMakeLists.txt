pointing_add_test(eval_test
  SOURCES metrics_test.cpp
  LIBS pointing::eval pointing::dataset pointing::common)
