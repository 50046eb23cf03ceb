# Owned by the capture work (issue 2).
add_library(pointing_capture STATIC
  calibration.cpp
  ros_camera_info.cpp
  rectification.cpp
  stereo_calibrate.cpp
  depth.cpp
  pairing.cpp
  stereo_source.cpp
  reconnecting_source.cpp
  source_files.cpp
  source_v4l2.cpp
  source_aravis.cpp
  take_writer.cpp)
add_library(pointing::capture ALIAS pointing_capture)
target_include_directories(pointing_capture PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pointing_capture
  PUBLIC pointing::common Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE pointing::dataset yaml-cpp spdlog::spdlog PkgConfig::ARAVIS PkgConfig::LIBV4L2 Threads::Threads)

foreach(tool pointing-record pointing-calibrate pointing-replay)
  add_executable(${tool} tools/${tool}.cpp)
  target_link_libraries(${tool} PRIVATE pointing::capture Boost::program_options
    nlohmann_json::nlohmann_json spdlog::spdlog)
endforeach()
