# SPDX-License-Identifier: Apache-2.0
# Tests that need a real SocketCAN interface run through tests/vcan/run-in-vcan: directly on
# vcan0 when the host kernel has CAN, otherwise inside a user-mode Linux guest. Included from
# tests/CMakeLists.txt.

set(SDH_VCAN_RUNNER "${CMAKE_CURRENT_LIST_DIR}/run-in-vcan")

# sdh_add_vcan_test(NAME <name> COMMAND <target or path> [ARGS...]
#                   [TIMEOUT <seconds>] [WORKING_DIRECTORY <dir>])
#
# Registers the CTest test "vcan: <name>", which runs the target's binary ($<TARGET_FILE:...>;
# a path is taken as it is) with ARGS through run-in-vcan. The command finds its interface in
# SDH_VCAN_INTERFACE (vcan0) and runs as root in the guest, stdin from /dev/null, with the
# test's environment (set_tests_properties(... ENVIRONMENT ...) reaches it). TIMEOUT (default
# 300 s) is the runner's, boot included: the runner kills a hung command or guest and says so;
# CTest's own TIMEOUT is 30 s more. Every such test has the label "vcan" (ctest -L vcan).
function(sdh_add_vcan_test)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME;TIMEOUT;WORKING_DIRECTORY" "COMMAND")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "sdh_add_vcan_test: unknown arguments ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_NAME OR NOT arg_COMMAND)
    message(FATAL_ERROR "sdh_add_vcan_test: NAME and COMMAND are required")
  endif()
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 300)
  endif()
  if(NOT arg_WORKING_DIRECTORY)
    set(arg_WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  endif()
  list(POP_FRONT arg_COMMAND program)
  if(TARGET "${program}")
    set(program "$<TARGET_FILE:${program}>")
  endif()
  add_test(NAME "vcan: ${arg_NAME}"
           COMMAND "${SDH_VCAN_RUNNER}" --timeout ${arg_TIMEOUT} -- "${program}" ${arg_COMMAND}
           WORKING_DIRECTORY "${arg_WORKING_DIRECTORY}")
  math(EXPR ctest_timeout "${arg_TIMEOUT} + 30")
  set_tests_properties("vcan: ${arg_NAME}" PROPERTIES TIMEOUT ${ctest_timeout} LABELS vcan)
endfunction()

# The runner and the kernel CAN stack under it: two candump sockets get one cansend frame.
add_test(NAME "vcan: runner smoke test"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan/run-in-vcan --timeout 60 --
                 ${CMAKE_CURRENT_SOURCE_DIR}/vcan/smoke-test)
set_tests_properties("vcan: runner smoke test" PROPERTIES TIMEOUT 90 LABELS vcan)
