// SPDX-License-Identifier: Apache-2.0
#pragma once
// Counts heap allocations made by this process while counting is on. Linking
// allocation_counter.cpp replaces the global operator new family and malloc, calloc, realloc,
// aligned_alloc and posix_memalign, so allocations from C and C++ code alike are seen.

#include <cstddef>

namespace sdh::test {

void start_counting_allocations();
/// Stops counting and returns how many allocations happened since start.
std::size_t stop_counting_allocations();

}  // namespace sdh::test
