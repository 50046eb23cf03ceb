pointing_add_test(sim_test SOURCES simulator_test.cpp renderer_test.cpp
  LIBS pointing::sim pointing::dataset pointing::capture ${OpenCV_LIBS})
