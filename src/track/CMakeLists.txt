# Owned by the tracking work (issue 5): 3D particle filters and the BodyTracker.
add_library(pointing_track STATIC particle_filter.cpp body_tracker.cpp elbow.cpp torso.cpp
  config.cpp)
add_library(pointing::track ALIAS pointing_track)
target_include_directories(pointing_track PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pointing_track PUBLIC pointing::detect pointing::dataset pointing::common
  Eigen3::Eigen ${OpenCV_LIBS} PRIVATE spdlog::spdlog yaml-cpp)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/pointing-track.cpp)
  add_executable(pointing-track tools/pointing-track.cpp)
  target_link_libraries(pointing-track PRIVATE pointing::track pointing::capture pointing::dataset
    Boost::program_options nlohmann_json::nlohmann_json spdlog::spdlog)
endif()
