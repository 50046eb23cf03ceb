pointing_add_test(training_test SOURCES training_test.cpp
  LIBS pointing::training pointing::dataset Eigen3::Eigen)
# Corpus-sized: simulates 12 subjects at 10 and 30 frames/s and trains on 10 of them.
if(TARGET pointing_sim)
  pointing_add_test(training_corpus_test SOURCES corpus_test.cpp
    LIBS pointing::training pointing::sim pointing::dataset Eigen3::Eigen
    LABELS slow TIMEOUT 900)
endif()
if(TARGET pointing-train)
  pointing_add_test(training_cli_test SOURCES cli_test.cpp
    LIBS pointing::training pointing::hmm pointing::dataset Eigen3::Eigen)
  add_dependencies(training_cli_test pointing-train)
  target_compile_definitions(training_cli_test PRIVATE
    POINTING_TRAIN_BINARY="$<TARGET_FILE:pointing-train>")
endif()
