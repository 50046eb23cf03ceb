pointing_add_test(sepo_test SOURCES selection_test.cpp object_tracker_test.cpp
  LIBS pointing::sepo pointing::direction pointing::dataset ${OpenCV_LIBS})
