// SPDX-License-Identifier: Apache-2.0
// Linked into every allocation-counting test binary: proves the counter sees C and C++
// allocations alike, so that a zero count elsewhere in the binary means something.
#include "allocation_counter.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <memory>
#include <vector>

TEST_CASE("the counter sees allocations, so a zero count means something", "[allocations]") {
  // Each pointer escapes into an empty asm statement so the compiler cannot elide the pair.
  const auto keep = [](void* p) { asm volatile("" : : "g"(p) : "memory"); };
  sdh::test::start_counting_allocations();
  auto p = std::make_unique<int>(3);
  keep(p.get());
  std::vector<double> v(100);
  keep(v.data());
  void* raw = std::malloc(16);
  keep(raw);
  const std::size_t counted = sdh::test::stop_counting_allocations();
  std::free(raw);
  CHECK(counted == 3);
}
