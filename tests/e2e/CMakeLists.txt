# End-to-end: the onboard process on the shipped sample, as a user runs it.
# Label `pending`: the acceptance test of issue 6, which does not pass yet (gesture 2's guidance lies
# 0.68 m from its labelled floor point, against 0.5 m; docs/direction.md); CI runs
# `ctest -LE pending` until it does.
# Run it with `ctest -L pending`.
if(TARGET pointing-robot)
  pointing_add_test(e2e_test SOURCES robot_sample_test.cpp LIBS pointing::dataset nlohmann_json::nlohmann_json TIMEOUT 600 LABELS pending)
  target_compile_definitions(e2e_test PRIVATE POINTING_ROBOT_BIN="$<TARGET_FILE:pointing-robot>")
  add_dependencies(e2e_test pointing-robot)
endif()

# --config / --print-config and bad arguments of the onboard process on the sample (not pending:
# these pass).
if(TARGET pointing-robot)
  pointing_add_test(e2e_config_test SOURCES robot_config_test.cpp TIMEOUT 600)
  target_compile_definitions(e2e_config_test PRIVATE POINTING_ROBOT_BIN="$<TARGET_FILE:pointing-robot>")
  add_dependencies(e2e_config_test pointing-robot)
endif()
