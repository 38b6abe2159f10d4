# SPDX-License-Identifier: Apache-2.0
# Real-time support: the periodic loop, SPSC queues, latency histograms, thread set-up.
add_library(sdh_rt STATIC src/latency_histogram.cpp src/periodic_loop.cpp src/realtime_setup.cpp)
target_include_directories(sdh_rt PUBLIC include)
find_package(Threads REQUIRED)
target_link_libraries(sdh_rt PUBLIC Threads::Threads)
