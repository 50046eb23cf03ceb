set(pipeline_test_sources events_test.cpp sinks_test.cpp recognizer_test.cpp config_test.cpp
    evaluate_test.cpp)
if(TARGET pointing_hmm)
  list(APPEND pipeline_test_sources cascade_provider_test.cpp)
endif()
pointing_add_test(pipeline_test
  SOURCES ${pipeline_test_sources}
  LIBS pointing::pipeline pointing::direction pointing::dataset pointing::common
       nlohmann_json::nlohmann_json Boost::boost Threads::Threads)
