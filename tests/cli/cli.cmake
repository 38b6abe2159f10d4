# SPDX-License-Identifier: Apache-2.0
# Every program's --help, --version (the project's version) and unknown options, run as a user
# runs them. Included from tests/CMakeLists.txt.
foreach(program sdh-teleopd sdh-replay sdh-teleop sdh-candump sdh-sim sdh-robustness)
  add_test(NAME "cli: ${program} --help, --version and an unknown option"
           COMMAND ${CMAKE_CURRENT_LIST_DIR}/conventional-options $<TARGET_FILE:${program}> ${PROJECT_VERSION})
  set_tests_properties("cli: ${program} --help, --version and an unknown option" PROPERTIES TIMEOUT 60)
endforeach()
