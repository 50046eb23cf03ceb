pointing_add_test(eval_test
  SOURCES metrics_test.cpp evaluate_test.cpp cli_test.cpp
  LIBS pointing::eval pointing::training pointing::dataset pointing::common)
# cli_test runs the real CLI.
add_dependencies(eval_test pointing-eval)
target_compile_definitions(eval_test PRIVATE POINTING_EVAL_BINARY="$<TARGET_FILE:pointing-eval>")
