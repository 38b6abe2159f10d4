// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the DSACON32m server needs from the emulated tactile pads: the latest frame of all six
// matrices, in the controller's texel order (dsacon_frame.hpp: matrix by matrix, each row by
// row, texel_index = offset(m) + y·cells_x + x), and when it was taken.

#include "sdh/link/dsacon_packet.hpp"

#include <cstdint>
#include <span>

namespace sdh::sim {

/// The SDH2's six matrices: 3 × (6×14 proximal + 6×13 distal) = 486 texels.
constexpr std::size_t kTexelCount = dsacon::kSdh2Texels;

class TactilePlant {
 public:
  virtual ~TactilePlant() = default;

  /// The latest frame: 12-bit counts (values above 4095 are sent as 4095).
  virtual std::span<const std::uint16_t, kTexelCount> latest_texels() const = 0;
  /// When that frame was taken, on the controller's millisecond clock (it wraps at 2^32).
  virtual std::uint32_t latest_timestamp_ms() const = 0;
};

}  // namespace sdh::sim
