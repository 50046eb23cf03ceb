pointing_add_bench(hmm_bench SOURCES hmm_bench.cpp LIBS pointing::hmm)
