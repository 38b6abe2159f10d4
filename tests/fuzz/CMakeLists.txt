# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets (clang only). Built with -DSDH_FUZZ=ON and CXX=clang++; scripts/fuzz runs
# each for a bounded time. Every target aborts on a broken invariant; ASan and UBSan catch the rest.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SDH_FUZZ needs clang (CXX=clang++-14)")
endif()

# All the fuzzers and what they link, and nothing else: scripts/fuzz builds just this.
add_custom_target(fuzzers)

# Every object of this build, libraries included, has libFuzzer's coverage counters
# (-fsanitize=fuzzer-no-link, top CMakeLists.txt); the targets alone link libFuzzer itself.
function(sdh_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  add_dependencies(fuzzers ${name})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

sdh_add_fuzzer(fuzz_can_stream sdh_link)
sdh_add_fuzzer(fuzz_dsacon_parser sdh_dsacon)
sdh_add_fuzzer(fuzz_sdh2_parser sdh_sdh2)
# The daemon's configuration loader, and the command socket's protocol from both of its ends.
sdh_add_fuzzer(fuzz_config sdh_daemon)
sdh_add_fuzzer(fuzz_command_line sdh_daemon sdh_client)
sdh_add_fuzzer(fuzz_client_replies sdh_client)
