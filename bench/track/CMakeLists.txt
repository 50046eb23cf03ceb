pointing_add_bench(track_bench SOURCES track_bench.cpp LIBS pointing::track ${OpenCV_LIBS})
target_include_directories(track_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/track)
