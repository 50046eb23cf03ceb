pointing_add_test(sim_test SOURCES simulator_test.cpp
  LIBS pointing::sim pointing::dataset pointing::capture)
