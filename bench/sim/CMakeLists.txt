pointing_add_bench(sim_bench SOURCES sim_bench.cpp LIBS pointing::sim pointing::dataset)
