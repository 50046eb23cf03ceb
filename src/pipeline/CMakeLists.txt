#The onboard process's event model, sinks and track-level recognizer.
add_library(pointing_pipeline STATIC events.cpp sinks.cpp recognizer.cpp)
    add_library(pointing::pipeline ALIAS pointing_pipeline)
        target_include_directories(pointing_pipeline PUBLIC ${PROJECT_SOURCE_DIR} / src)
            target_link_libraries(pointing_pipeline PUBLIC pointing::direction pointing::dataset
                                      nlohmann_json::nlohmann_json Eigen3::Eigen PRIVATE
                                          pointing::common Boost::boost Threads::Threads)
