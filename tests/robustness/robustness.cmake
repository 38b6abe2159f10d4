# SPDX-License-Identifier: Apache-2.0
# A fixed set of the randomized robustness episodes, and the control experiment without the
# friction check. Included from tests/CMakeLists.txt, where catch_main is defined.
add_executable(robustness_tests ${CMAKE_CURRENT_LIST_DIR}/test_robustness.cpp)
target_link_libraries(robustness_tests PRIVATE sdh_robustness catch_main)
# Label long: minutes under the sanitizers, and the same code as the short tests (see .ci/run).
catch_discover_tests(robustness_tests TEST_PREFIX "robustness: " PROPERTIES LABELS long TIMEOUT 300)

# One episode, seconds: not long, so it runs with the short tests.
add_executable(press_log_tests ${CMAKE_CURRENT_LIST_DIR}/test_press_log.cpp)
target_link_libraries(press_log_tests PRIVATE sdh_robustness catch_main)
catch_discover_tests(press_log_tests TEST_PREFIX "robustness: " PROPERTIES TIMEOUT 120)

# The uncertainty model's fit on a synthetic press log of known coefficients.
add_test(NAME "robustness: fit-uncertainty recovers a press log's coefficients and fits its coverage"
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/test_fit_uncertainty.py
                 ${PROJECT_SOURCE_DIR}/tools/robustness/fit-uncertainty)
set_tests_properties("robustness: fit-uncertainty recovers a press log's coefficients and fits its coverage"
                     PROPERTIES TIMEOUT 120)
