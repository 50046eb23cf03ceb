# The onboard process's event model, sinks and track-level recognizer.
add_library(pointing_pipeline STATIC events.cpp sinks.cpp recognizer.cpp config.cpp evaluate.cpp
  trace.cpp)
add_library(pointing::pipeline ALIAS pointing_pipeline)
target_include_directories(pointing_pipeline PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pointing_pipeline
  PUBLIC pointing::direction pointing::dataset nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE pointing::common Boost::boost Threads::Threads yaml-cpp)
# The cascade adapter, when src/hmm is part of the build (it is added before this folder).
if(TARGET pointing_hmm)
  target_sources(pointing_pipeline PRIVATE cascade_provider.cpp)
  target_link_libraries(pointing_pipeline PUBLIC pointing::hmm)
  target_compile_definitions(pointing_pipeline PUBLIC POINTING_HAVE_CASCADE=1)
endif()

add_executable(pointing-recognize tools/pointing-recognize.cpp)
target_link_libraries(pointing-recognize PRIVATE pointing::pipeline pointing::dataset pointing::common
  Boost::program_options spdlog::spdlog)

# The onboard process: source -> tracker -> cascade -> recognizer -> events.
if(TARGET pointing_track AND TARGET pointing_hmm)
  add_executable(pointing-robot tools/pointing-robot.cpp)
  target_link_libraries(pointing-robot PRIVATE pointing::pipeline pointing::track pointing::detect
    pointing::sepo
    pointing::capture pointing::dataset pointing::common Boost::program_options spdlog::spdlog
    ${OpenCV_LIBS})
endif()

# The chain per stage on one core (issue 8); renders its take in memory with src/sim.
if(TARGET pointing_track AND TARGET pointing_hmm AND EXISTS ${PROJECT_SOURCE_DIR}/src/sim/CMakeLists.txt)
  add_executable(pointing-bench tools/pointing-bench.cpp)
  target_link_libraries(pointing-bench PRIVATE pointing::pipeline pointing::track pointing::detect
    pointing::capture pointing::sim pointing::hmm pointing::dataset pointing::common
    Boost::program_options spdlog::spdlog nlohmann_json::nlohmann_json ${OpenCV_LIBS})
endif()
