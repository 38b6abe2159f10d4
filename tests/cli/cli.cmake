# SPDX-License-Identifier: Apache-2.0
# Every program's --help, --version (the project's version) and unknown options, run as a user
# runs them. Included from tests/CMakeLists.txt.
foreach(program sdh-teleopd sdh-replay sdh-teleop sdh-candump sdh-sim sdh-robustness)
  add_test(NAME "cli: ${program} --help, --version and an unknown option"
           COMMAND ${CMAKE_CURRENT_LIST_DIR}/conventional-options $<TARGET_FILE:${program}> ${PROJECT_VERSION})
  set_tests_properties("cli: ${program} --help, --version and an unknown option" PROPERTIES TIMEOUT 60)
endforeach()

# Each program's exit statuses: its manual page and its --help list the same, and a usage error
# exits 2.
foreach(pair sdh-teleopd:sdh-teleopd.8 sdh-replay:sdh-replay.1 sdh-teleop:sdh-teleop.1 sdh-candump:sdh-candump.1
        sdh-sim:sdh-sim.1 sdh-robustness:sdh-robustness.1)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 program)
  list(GET pair 1 page)
  add_test(NAME "cli: ${program} documents its exit statuses, a usage error exits 2"
           COMMAND ${CMAKE_CURRENT_LIST_DIR}/exit-statuses $<TARGET_FILE:${program}> ${PROJECT_SOURCE_DIR}/man/${page})
  set_tests_properties("cli: ${program} documents its exit statuses, a usage error exits 2" PROPERTIES TIMEOUT 60)
endforeach()
