pointing_add_test(pipeline_test
  SOURCES events_test.cpp sinks_test.cpp recognizer_test.cpp config_test.cpp evaluate_test.cpp
  LIBS pointing::pipeline pointing::direction pointing::dataset pointing::common
       nlohmann_json::nlohmann_json Boost::boost Threads::Threads)
