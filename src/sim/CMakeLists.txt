# Owned by the simulator work (issue 3).
add_library(pointing_sim STATIC world.cpp person.cpp script.cpp noise.cpp simulator.cpp check.cpp renderer.cpp
  sepo_scenes.cpp ceiling.cpp)
add_library(pointing::sim ALIAS pointing_sim)
target_include_directories(pointing_sim PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pointing_sim
  PUBLIC pointing::dataset pointing::capture pointing::direction Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE pointing::common pointing::hmm nlohmann_json::nlohmann_json spdlog::spdlog)

add_executable(pointing-sim tools/pointing-sim.cpp)
target_link_libraries(pointing-sim PRIVATE pointing::sim pointing::dataset nlohmann_json::nlohmann_json
  spdlog::spdlog Boost::program_options)
