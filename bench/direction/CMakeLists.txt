pointing_add_bench(direction_bench SOURCES direction_bench.cpp LIBS pointing::direction Eigen3::Eigen)
