set(pipeline_test_sources events_test.cpp sinks_test.cpp recognizer_test.cpp config_test.cpp
    evaluate_test.cpp)
if(TARGET pointing_hmm)
  list(APPEND pipeline_test_sources cascade_provider_test.cpp)
endif()
pointing_add_test(pipeline_test
  SOURCES ${pipeline_test_sources}
  LIBS pointing::pipeline pointing::direction pointing::dataset pointing::common
       nlohmann_json::nlohmann_json Boost::boost Threads::Threads)

# Issue 8: a counting operator new over the onboard chain in the steady state (its own executable:
# the replacement operator new is global). -rdynamic names the call sites it prints.
if(TARGET pointing_track AND TARGET pointing_hmm AND EXISTS ${PROJECT_SOURCE_DIR}/src/sim/CMakeLists.txt)
  set(allocation_libs pointing::pipeline pointing::track pointing::detect pointing::capture
      pointing::sim pointing::hmm pointing::dataset ${OpenCV_LIBS})
  pointing_add_test(pipeline_allocation_test SOURCES allocation_test.cpp LIBS ${allocation_libs}
    LABELS slow)
  target_link_options(pipeline_allocation_test PRIVATE -rdynamic)
  # The same over every stage (src/capture, src/detect, src/track, src/hmm): issue 8's acceptance.
  pointing_add_test(pipeline_allocation_chain_test SOURCES allocation_test.cpp
    LIBS ${allocation_libs} LABELS slow)
  target_link_options(pipeline_allocation_chain_test PRIVATE -rdynamic)
  target_compile_definitions(pipeline_allocation_chain_test PRIVATE POINTING_ALLOCATION_WHOLE_CHAIN=1)
endif()

# pointing-recognize run as a user runs it, on the shipped sample's tracks.
if(TARGET pointing-recognize)
  pointing_add_test(pipeline_recognize_cli_test SOURCES recognize_cli_test.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(pipeline_recognize_cli_test PRIVATE
    POINTING_RECOGNIZE_BIN="$<TARGET_FILE:pointing-recognize>")
  add_dependencies(pipeline_recognize_cli_test pointing-recognize)
endif()
