# SEPO's selection interface (issue 10): the selection state machine of Fig. 3 and the CamShift
# tracker of the selected object (section II.C).
add_library(pointing_sepo STATIC selection.cpp object_tracker.cpp interface.cpp)
add_library(pointing::sepo ALIAS pointing_sepo)
target_include_directories(pointing_sepo PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pointing_sepo
  PUBLIC pointing::dataset pointing::direction Eigen3::Eigen opencv_core nlohmann_json::nlohmann_json
  PRIVATE pointing::common pointing::capture opencv_imgproc opencv_video)

# The scenes live in src/sim (sim/sepo_scenes.h); this tool writes them.
add_executable(pointing-sepo-sim tools/pointing-sepo-sim.cpp)
target_link_libraries(pointing-sepo-sim PRIVATE pointing::sim nlohmann_json::nlohmann_json
  spdlog::spdlog Boost::program_options)
