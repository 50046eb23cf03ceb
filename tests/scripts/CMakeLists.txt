# The Python tools of scripts/ and training/, run by ctest with Debian's python3 and its numpy
# (scripts/setup.sh): /usr/bin/python3 first, as training/eval/report.h does.
find_program(POINTING_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(POINTING_PYTHON3 python3 REQUIRED)
add_test(NAME PhaseErrors.BucketsOfAHandMadeTrace
         COMMAND ${POINTING_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/phase_errors_test.py
                 ${PROJECT_SOURCE_DIR}/scripts/phase_errors.py)
set_tests_properties(PhaseErrors.BucketsOfAHandMadeTrace PROPERTIES TIMEOUT 60)
add_test(NAME PhaseEvents.EachEventHoldsUntilTheNext
         COMMAND ${POINTING_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/phase_events_test.py
                 ${PROJECT_SOURCE_DIR}/src/pipeline/tools/phase_events.py)
set_tests_properties(PhaseEvents.EachEventHoldsUntilTheNext PROPERTIES TIMEOUT 60)
# training/track_dataset.sh (bash) on the shipped sample, against pointing-track itself.
add_test(NAME TrackDataset.WritesTheTrackersRowsWithTheConfigAndRefusesBadInput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/track_dataset_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(TrackDataset.WritesTheTrackersRowsWithTheConfigAndRefusesBadInput
                     PROPERTIES TIMEOUT 120)
# src/pipeline/tools/evaluate-rendered.sh (bash + rendered_table.py) on the shipped sample: 3 runs
# of pointing-robot and 21 of pointing-recognize, whose code the sanitizer job covers in their own
# tests, so `slow` keeps this script test out of it.
add_test(NAME EvaluateRendered.ScoresTheSampleAndAveragesTrackerSeeds
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/evaluate_rendered_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(EvaluateRendered.ScoresTheSampleAndAveragesTrackerSeeds PROPERTIES TIMEOUT 180
                                                                                  LABELS slow)
# training/guidance_scale.py: its AUC and floor point, and the scale study on two corpora.
add_test(NAME GuidanceScale.KnownAnswersAndScalesApartOnTrueJoints
         COMMAND ${POINTING_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/guidance_scale_test.py
                 ${PROJECT_SOURCE_DIR}/training/guidance_scale.py $<TARGET_FILE:pointing-sim>)
set_tests_properties(GuidanceScale.KnownAnswersAndScalesApartOnTrueJoints PROPERTIES TIMEOUT 120)
