if(TARGET pointing_hmm)
  pointing_add_bench(pipeline_bench SOURCES pipeline_bench.cpp
    LIBS pointing::pipeline pointing::direction pointing::dataset pointing::hmm Eigen3::Eigen)
endif()
