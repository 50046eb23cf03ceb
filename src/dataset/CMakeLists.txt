add_library(pointing_dataset STATIC types.cpp csv.cpp io.cpp)
add_library(pointing::dataset ALIAS pointing_dataset)
target_include_directories(pointing_dataset PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pointing_dataset PUBLIC pointing::common Eigen3::Eigen PRIVATE yaml-cpp)
