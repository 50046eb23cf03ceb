# pointing::hmm: GMM-HMM library, stage-1 hemisphere HMM, stage-2 spotting HMMs, Cascade.
# Eigen only in the public interface (no OpenCV); yaml-cpp privately for model files.
add_library(pointing_hmm STATIC
  gaussian_mixture.cpp hmm.cpp hemisphere.cpp spotting.cpp body.cpp cascade.cpp model_io.cpp)
add_library(pointing::hmm ALIAS pointing_hmm)
target_include_directories(pointing_hmm PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_features(pointing_hmm PUBLIC cxx_std_20)
target_link_libraries(pointing_hmm PUBLIC pointing::common Eigen3::Eigen PRIVATE yaml-cpp)
