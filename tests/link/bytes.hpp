// SPDX-License-Identifier: Apache-2.0
#pragma once
// Byte strings for the link tests, written the way the protocol references write them.

#include <cstdint>
#include <initializer_list>
#include <string_view>
#include <vector>

namespace sdh::test {

using Bytes = std::vector<std::uint8_t>;

/// "85 1d 07 00000000" → {0x85, 0x1D, 0x07, 0, 0, 0, 0}; anything but hex digits is ignored.
inline Bytes hex(std::string_view text) {
  Bytes out;
  int high = -1;
  for (const char c : text) {
    int nibble = -1;
    if (c >= '0' && c <= '9') nibble = c - '0';
    if (c >= 'a' && c <= 'f') nibble = c - 'a' + 10;
    if (c >= 'A' && c <= 'F') nibble = c - 'A' + 10;
    if (nibble < 0) continue;
    if (high < 0) {
      high = nibble;
    } else {
      out.push_back(static_cast<std::uint8_t>(high * 16 + nibble));
      high = -1;
    }
  }
  return out;
}

inline Bytes ascii(std::string_view text) { return {text.begin(), text.end()}; }

inline Bytes operator+(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

inline Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& part : parts) out.insert(out.end(), part.begin(), part.end());
  return out;
}

}  // namespace sdh::test
