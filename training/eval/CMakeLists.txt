# pointing::eval: metrics, the cross-validation runner and the report writer (issue 7), and the
# pointing-eval CLI. Offline code: may use anything the training library uses.
add_library(pointing_eval STATIC metrics.cpp evaluate.cpp report.cpp sepo.cpp)
add_library(pointing::eval ALIAS pointing_eval)
# Headers are included as "eval/<file>.h".
target_include_directories(pointing_eval PUBLIC ${PROJECT_SOURCE_DIR}/training)
target_compile_features(pointing_eval PUBLIC cxx_std_20)
target_link_libraries(pointing_eval
  PUBLIC pointing::training pointing::dataset pointing::direction pointing::hmm pointing::sepo
    nlohmann_json::nlohmann_json
  PRIVATE pointing::pipeline pointing::common spdlog::spdlog Threads::Threads)

add_executable(pointing-eval tools/pointing-eval.cpp)
target_link_libraries(pointing-eval PRIVATE pointing::eval pointing::dataset pointing::common
  spdlog::spdlog Boost::program_options)
