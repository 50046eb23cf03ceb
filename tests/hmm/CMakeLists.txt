pointing_add_test(hmm_test
  SOURCES gmm_test.cpp hmm_test.cpp reference_test.cpp hemisphere_test.cpp spotting_test.cpp
          model_io_test.cpp cascade_test.cpp
  LIBS pointing::hmm Eigen3::Eigen)
