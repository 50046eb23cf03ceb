pointing_add_test(direction_test
  SOURCES ray_test.cpp estimators_test.cpp task_test.cpp hit_point_test.cpp
  LIBS pointing::direction pointing::dataset Eigen3::Eigen)
