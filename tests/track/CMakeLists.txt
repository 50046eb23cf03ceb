pointing_add_test(track_test
  SOURCES particle_filter_test.cpp body_tracker_test.cpp
  LIBS pointing::track pointing::detect pointing::dataset ${OpenCV_LIBS})
