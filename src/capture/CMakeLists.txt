# Owned by the capture work (issue 2). Sources are added as they land.
add_library(pointing_capture STATIC calibration.cpp)
add_library(pointing::capture ALIAS pointing_capture)
target_include_directories(pointing_capture PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pointing_capture PUBLIC pointing::common ${OpenCV_LIBS} PRIVATE pointing::dataset)
