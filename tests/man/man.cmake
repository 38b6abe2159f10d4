# SPDX-License-Identifier: Apache-2.0
# The manual pages (man/): each renders with man -l without a warning, names every option and
# subcommand its program's --help lists, and the configuration's page every key of the shipped
# file, so that neither can drift from the code. Included from tests/CMakeLists.txt.
set(sdh_man_pages sdh-teleopd:sdh-teleopd.8 sdh-replay:sdh-replay.1 sdh-teleop:sdh-teleop.1 sdh-candump:sdh-candump.1 sdh-sim:sdh-sim.1
    sdh-robustness:sdh-robustness.1)
foreach(pair ${sdh_man_pages})
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 program)
  list(GET pair 1 page)
  add_test(NAME "man: ${page} renders and names every option of ${program} --help"
           COMMAND ${CMAKE_CURRENT_LIST_DIR}/check-man-page ${PROJECT_SOURCE_DIR}/man/${page}
                   --program $<TARGET_FILE:${program}>)
  set_tests_properties("man: ${page} renders and names every option of ${program} --help" PROPERTIES
                       TIMEOUT 60 LABELS man)
endforeach()
add_test(NAME "man: sdh-teleopd.toml.5 renders and names every key of the shipped configuration"
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/check-man-page ${PROJECT_SOURCE_DIR}/man/sdh-teleopd.toml.5
                 --config ${PROJECT_SOURCE_DIR}/config/sdh-teleopd.toml)
set_tests_properties("man: sdh-teleopd.toml.5 renders and names every key of the shipped configuration"
                     PROPERTIES TIMEOUT 60 LABELS man)
