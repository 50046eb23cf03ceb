# Offline training (issue 4) and, later, evaluation (issue 7).
# pointing_training: takes -> training samples, training both stages, running a trained cascade;
# shared by pointing-train and the future pointing-eval.
add_library(pointing_training STATIC training.cpp)
add_library(pointing::training ALIAS pointing_training)
target_include_directories(pointing_training PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pointing_training PUBLIC pointing::hmm pointing::dataset Eigen3::Eigen
  PRIVATE pointing::pipeline)  # the tracks.csv -> cascade adapter (pipeline/cascade_provider.h)

add_executable(pointing-train pointing_train.cpp)
target_link_libraries(pointing-train PRIVATE pointing::training Boost::program_options
  Boost::timer spdlog::spdlog)

# pointing::eval and pointing-eval (issue 7) live in training/eval and reuse pointing::training.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/eval/CMakeLists.txt)
  add_subdirectory(eval)
endif()
