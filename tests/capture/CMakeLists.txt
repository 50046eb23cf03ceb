# Capture tests (issue 2). calibration_file_test.cpp is the lead's (calibration.yml load/save).
find_program(ARV_FAKE_GV_CAMERA NAMES arv-fake-gv-camera-0.8 REQUIRED)
set(capture_test_sources
  pairing_test.cpp
  source_test.cpp
  aravis_test.cpp
  calibrate_test.cpp
  ros_camera_info_test.cpp
  depth_test.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/calibration_file_test.cpp)
  list(APPEND capture_test_sources calibration_file_test.cpp)
endif()
pointing_add_test(capture_test SOURCES ${capture_test_sources}
  LIBS pointing::capture pointing::dataset nlohmann_json::nlohmann_json PkgConfig::ARAVIS
  TIMEOUT 120)
target_compile_definitions(capture_test PRIVATE
  POINTING_RECORD_EXE="$<TARGET_FILE:pointing-record>"
  POINTING_REPLAY_EXE="$<TARGET_FILE:pointing-replay>"
  POINTING_CALIBRATE_EXE="$<TARGET_FILE:pointing-calibrate>"
  ARV_FAKE_GV_CAMERA_EXE="${ARV_FAKE_GV_CAMERA}")
add_dependencies(capture_test pointing-record pointing-replay pointing-calibrate)
