pointing_add_test(detect_test
  SOURCES camera_test.cpp depth_test.cpp person_test.cpp face_test.cpp skin_test.cpp hands_test.cpp
  LIBS pointing::detect ${OpenCV_LIBS})
