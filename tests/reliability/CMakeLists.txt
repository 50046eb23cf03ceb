# Reliability tests (issue 9).
# Crashes the fuzzers found, as regressions (fast; also in the sanitizer run).
pointing_add_test(reliability_parser_test SOURCES parser_regression_test.cpp
  LIBS pointing::pipeline pointing::hmm pointing::capture pointing::common)
# Runtime faults: pointing-robot over rendered fault takes (rendering and tracking about 2,200
# frames: label slow, not in the sanitizer run).
if(TARGET pointing-robot)
  pointing_add_test(reliability_runtime_test SOURCES runtime_faults_test.cpp
    LIBS pointing::sim pointing::dataset pointing::common nlohmann_json::nlohmann_json
    LABELS slow TIMEOUT 1800)
  target_compile_definitions(reliability_runtime_test PRIVATE
    POINTING_ROBOT_BIN="$<TARGET_FILE:pointing-robot>")
  add_dependencies(reliability_runtime_test pointing-robot)
endif()
