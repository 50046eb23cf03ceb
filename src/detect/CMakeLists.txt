# Owned by the tracking work (issue 5): person segmentation, face, skin model, hands, local depth.
add_library(pointing_detect STATIC camera.cpp depth.cpp person.cpp face.cpp skin.cpp hands.cpp)
add_library(pointing::detect ALIAS pointing_detect)
target_include_directories(pointing_detect PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pointing_detect PUBLIC pointing::common Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE spdlog::spdlog)
