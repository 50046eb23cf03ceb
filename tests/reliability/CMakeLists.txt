# Reliability tests (issue 9). Added from tests/sim/CMakeLists.txt until tests/CMakeLists.txt lists
# `reliability`; the guard keeps the two from adding it twice.
if(TARGET reliability_parser_test)
  return()
endif()
# Crashes the fuzzers found, as regressions (fast; also in the sanitizer run).
pointing_add_test(reliability_parser_test SOURCES parser_regression_test.cpp
  LIBS pointing::pipeline pointing::hmm pointing::common)
# Runtime faults: pointing-robot over rendered fault takes (rendering and tracking about 2,000
# frames: label slow, not in the sanitizer run). leave_view is `pending`: after the person walks
# back into view the tracker takes more than 3 s, or never, to find one hand again
# (docs/reliability.md; the tracker is issue 5's).
if(TARGET pointing-robot)
  pointing_add_test(reliability_runtime_test SOURCES runtime_faults_test.cpp
    LIBS pointing::sim pointing::dataset pointing::common nlohmann_json::nlohmann_json
    LABELS slow TIMEOUT 1800)
  pointing_add_test(reliability_runtime_pending_test SOURCES runtime_faults_test.cpp
    LIBS pointing::sim pointing::dataset pointing::common nlohmann_json::nlohmann_json
    LABELS pending TIMEOUT 1800)
  target_compile_definitions(reliability_runtime_pending_test PRIVATE POINTING_PENDING_SCENARIOS)
  foreach(test reliability_runtime_test reliability_runtime_pending_test)
    target_compile_definitions(${test} PRIVATE POINTING_ROBOT_BIN="$<TARGET_FILE:pointing-robot>")
    add_dependencies(${test} pointing-robot)
  endforeach()
endif()
