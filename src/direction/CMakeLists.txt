# Pointing direction, task resolution and SEPO's hit point. Eigen only (no OpenCV).
add_library(pointing_direction STATIC ray.cpp estimators.cpp task.cpp hit_point.cpp)
add_library(pointing::direction ALIAS pointing_direction)
target_include_directories(pointing_direction PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pointing_direction PUBLIC pointing::dataset Eigen3::Eigen PRIVATE pointing::common)
