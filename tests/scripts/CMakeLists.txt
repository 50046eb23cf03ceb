# The Python tools of scripts/, run by ctest with Debian's python3 (scripts/setup.sh).
find_program(POINTING_PYTHON3 python3 REQUIRED)
add_test(NAME PhaseErrors.BucketsOfAHandMadeTrace
         COMMAND ${POINTING_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/phase_errors_test.py
                 ${PROJECT_SOURCE_DIR}/scripts/phase_errors.py)
set_tests_properties(PhaseErrors.BucketsOfAHandMadeTrace PROPERTIES TIMEOUT 60)
