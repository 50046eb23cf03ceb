pointing_add_test(hmm_test
  SOURCES gmm_test.cpp hmm_test.cpp reference_test.cpp hemisphere_test.cpp spotting_test.cpp
          model_io_test.cpp cascade_test.cpp
  LIBS pointing::hmm Eigen3::Eigen)

# Issue 8: malloc counted over the cascade's steady state (Eigen allocates through malloc). Not in
# the sanitizer build: its allocator replaces malloc, which this test interposes.
if(NOT POINTING_SANITIZE)
  pointing_add_test(hmm_malloc_test SOURCES malloc_test.cpp LIBS pointing::hmm Eigen3::Eigen)
endif()
