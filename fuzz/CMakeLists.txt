# libFuzzer targets, one per parser. Configure with clang and -DPOINTING_FUZZ=ON (see .ci/run).
function(pointing_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

pointing_add_fuzzer(fuzz_tracks SOURCES dataset_fuzzer.cpp LIBS pointing::dataset)
target_compile_definitions(fuzz_tracks PRIVATE POINTING_FUZZ_TRACKS)
pointing_add_fuzzer(fuzz_labels SOURCES dataset_fuzzer.cpp LIBS pointing::dataset)
target_compile_definitions(fuzz_labels PRIVATE POINTING_FUZZ_LABELS)
pointing_add_fuzzer(fuzz_frames SOURCES dataset_fuzzer.cpp LIBS pointing::dataset)
target_compile_definitions(fuzz_frames PRIVATE POINTING_FUZZ_FRAMES)
pointing_add_fuzzer(fuzz_scene SOURCES dataset_fuzzer.cpp LIBS pointing::dataset)
target_compile_definitions(fuzz_scene PRIVATE POINTING_FUZZ_SCENE)
pointing_add_fuzzer(fuzz_meta SOURCES dataset_fuzzer.cpp LIBS pointing::dataset)
target_compile_definitions(fuzz_meta PRIVATE POINTING_FUZZ_META)
pointing_add_fuzzer(fuzz_calibration SOURCES calibration_fuzzer.cpp LIBS pointing::capture)
# Model files (kind hmm, hemisphere_hmm, spotting_hmms) and the config (recognizer and tracker).
pointing_add_fuzzer(fuzz_hmm SOURCES model_fuzzer.cpp LIBS pointing::hmm pointing::common)
pointing_add_fuzzer(fuzz_hemisphere SOURCES model_fuzzer.cpp LIBS pointing::hmm pointing::common)
target_compile_definitions(fuzz_hemisphere PRIVATE POINTING_FUZZ_HEMISPHERE)
pointing_add_fuzzer(fuzz_spotting SOURCES model_fuzzer.cpp LIBS pointing::hmm pointing::common)
target_compile_definitions(fuzz_spotting PRIVATE POINTING_FUZZ_SPOTTING)
pointing_add_fuzzer(fuzz_config SOURCES config_fuzzer.cpp
  LIBS pointing::pipeline pointing::track pointing::common)

add_custom_target(pointing_fuzzers DEPENDS fuzz_tracks fuzz_labels fuzz_frames fuzz_scene fuzz_meta
  fuzz_calibration fuzz_hmm fuzz_hemisphere fuzz_spotting fuzz_config)
