pointing_add_bench(detect_bench SOURCES detect_bench.cpp LIBS pointing::detect ${OpenCV_LIBS})
target_include_directories(detect_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/track)
