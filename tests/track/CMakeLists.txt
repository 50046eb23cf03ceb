pointing_add_test(track_test
  SOURCES particle_filter_test.cpp body_tracker_test.cpp elbow_test.cpp torso_test.cpp config_test.cpp
  LIBS pointing::track pointing::detect pointing::dataset spdlog::spdlog ${OpenCV_LIBS})
# Issue 5 acceptance on takes rendered in memory by src/sim (640x480). Slow: renders and tracks
# about 450 frames.
pointing_add_test(track_rendered_test
  SOURCES rendered_take_test.cpp
  LIBS pointing::track pointing::detect pointing::sim pointing::dataset spdlog::spdlog ${OpenCV_LIBS}
  LABELS slow TIMEOUT 900)
# Crossing hands (fault take): no swap. Slow: renders and tracks 404 frames.
pointing_add_test(track_crossing_test
  SOURCES rendered_crossing_test.cpp
  LIBS pointing::track pointing::detect pointing::sim pointing::dataset spdlog::spdlog ${OpenCV_LIBS}
  LABELS slow TIMEOUT 900)
# A hand leaving the view and coming back (fault take): recovered within 10 frames. Slow: renders
# and tracks 601 frames.
pointing_add_test(track_fault_test
  SOURCES rendered_fault_test.cpp
  LIBS pointing::track pointing::detect pointing::sim pointing::dataset spdlog::spdlog ${OpenCV_LIBS}
  LABELS slow TIMEOUT 900)
# The pointing-track tool on the shipped sample.
if(TARGET pointing-track)
  pointing_add_test(track_cli_test SOURCES cli_test.cpp LIBS pointing::dataset)
  target_compile_definitions(track_cli_test PRIVATE
    POINTING_TRACK_BIN="$<TARGET_FILE:pointing-track>")
  add_dependencies(track_cli_test pointing-track)
endif()
