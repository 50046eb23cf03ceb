pointing_add_bench(capture_bench SOURCES capture_bench.cpp LIBS pointing::capture)
