# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(sdh-teleop VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# Assertions stay on in RelWithDebInfo: Eigen's EIGEN_RUNTIME_NO_MALLOC check is an assertion.
# Line tables only: backtraces and reports still name file and line, and the build takes a
# fifth less time than with -g. CMAKE_BUILD_TYPE=Debug has the debugger's full view.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1")

option(SDH_WERROR "Treat warnings as errors (CI)" OFF)
option(SDH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SDH_BENCHMARKS "Build the Google Benchmark targets" OFF)
option(SDH_FUZZ "Build the libFuzzer targets (clang; implies the sanitizers)" OFF)
option(SDH_TSAN "Build with ThreadSanitizer, for the tests labelled threads (not with SDH_SANITIZE)" OFF)
if(SDH_FUZZ)
  set(SDH_SANITIZE ON)
endif()
if(SDH_TSAN AND SDH_SANITIZE)
  message(FATAL_ERROR "SDH_TSAN cannot be combined with SDH_SANITIZE or SDH_FUZZ: one sanitizer runtime per process")
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(SDH_WERROR)
  add_compile_options(-Werror)
endif()
if(SDH_SANITIZE)
  # -O1, as the sanitizers' authors advise: with line tables, the instrumented build takes about
  # half as long as at -O2 -g.
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false positives inside libstdc++ under ASan.
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
  if(SDH_FUZZ)
    # Every library of the fuzz build carries libFuzzer's coverage counters, not only the
    # targets' own files: without them the fuzzers are blind inside the parsers they call. The
    # targets alone link libFuzzer's main (-fsanitize=fuzzer, tests/fuzz/CMakeLists.txt).
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()
if(SDH_TSAN)
  # -O1 as for the other sanitizers. .ci/run builds only the target threads_tests, what the tests
  # labelled threads run (the daemon's real-time and socket threads together), and runs just those.
  # The heap-allocation counting tests stay out, as under SDH_SANITIZE: TSan replaces malloc.
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The project's version for the programs' --version: sdh/version.hpp, generated from the
# project() line above, through the sdh_version target.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/sdh/version.hpp @ONLY)
add_library(sdh_version INTERFACE)
target_include_directories(sdh_version INTERFACE ${PROJECT_BINARY_DIR}/generated)
include(cmake/acceptance.cmake)

# The programs' command-line checks (CLI11 ranges that print their bounds readably).
find_package(CLI11 REQUIRED CONFIG)
add_library(sdh_cli INTERFACE)
target_include_directories(sdh_cli INTERFACE src/cli)
target_link_libraries(sdh_cli INTERFACE CLI11::CLI11)

# The manipulation core: pure, allocation-free, exception-free.
add_library(sdh_core STATIC
  src/core/codes.cpp
  src/core/contact_geometry.cpp
  src/core/core.cpp
  src/core/friction.cpp
  src/core/geometry.cpp
  src/core/kinematics.cpp
  src/core/orientation.cpp
  src/core/params.cpp
  src/core/sdh_axes.cpp
  src/core/slip.cpp
  src/core/strategy.cpp
  src/core/tactile.cpp
)
target_include_directories(sdh_core PUBLIC include)
target_link_libraries(sdh_core PUBLIC Eigen3::Eigen)
# Every user of the core sees the same Eigen configuration (one definition rule), and any heap
# use by Eigen while a test has forbidden it is an assertion failure.
target_compile_definitions(sdh_core PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(sdh_core PRIVATE -fno-exceptions)

add_subdirectory(rt)
add_subdirectory(src/daemon)
add_subdirectory(src/client)
add_subdirectory(systemd)
add_subdirectory(man)
add_subdirectory(can)
add_subdirectory(tests/support)
add_subdirectory(tools)
include(bench/loop_latency.cmake)
add_subdirectory(vcan-sim)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(SDH_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SDH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
