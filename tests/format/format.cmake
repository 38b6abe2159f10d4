# SPDX-License-Identifier: Apache-2.0
# The sources' conventions that the compiler does not check. Included from tests/CMakeLists.txt.
add_test(NAME "sources: no test name holds a semicolon (ctest would run neither half)"
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/check-test-names ${CMAKE_SOURCE_DIR})
add_test(NAME "sources: every .cpp and .hpp as .clang-format has it"
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/check-format ${CMAKE_SOURCE_DIR})
