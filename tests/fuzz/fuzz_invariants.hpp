// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the fuzz targets assert beyond "no crash": a broken invariant aborts, which libFuzzer
// reports with the input that broke it.

#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace sdh::fuzz {

inline void require(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "invariant broken: %s\n", what);
  std::abort();
}

/// `part` lies inside `whole` (an empty part anywhere).
inline bool within(std::string_view part, std::string_view whole) {
  return part.empty() || (part.data() >= whole.data() && part.data() + part.size() <= whole.data() + whole.size());
}

}  // namespace sdh::fuzz
