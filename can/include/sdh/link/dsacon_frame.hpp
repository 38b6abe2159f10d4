// SPDX-License-Identifier: Apache-2.0
#pragma once
// The payload of a full frame (command 0x00), pushed by the controller while acquisition runs:
//
//   timestamp u32 LE (ms, the controller's clock) | flags u8 (bit 0: RLE) | texel data
//
// Raw data is one u16 LE per texel. RLE data is u16 LE units, value = unit & 0x0FFF and
// repeat count = unit >> 12. Texels are in matrix order, each matrix row by row:
// index = texel_offset(m) + y·cells_x + x.

#include "sdh/link/dsacon_packet.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace sdh::dsacon {

constexpr std::size_t kMaxMatrices = 6;
constexpr std::uint8_t kFrameFlagRle = 1u << 0;
/// Texels are 12-bit: the RLE unit has no room for more.
constexpr std::uint16_t kMaxFrameTexelValue = 0x0FFF;
constexpr unsigned kMaxRleRun = 15;

enum class Part : std::uint8_t { proximal = 0, distal = 1 };

/// The controller's matrix number of a finger's pad (SDH2 fingers 0, 1, 2).
constexpr std::size_t matrix_index(std::size_t finger, Part part) {
  return finger * 2 + static_cast<std::size_t>(part);
}

/// One matrix's grid as its matrix info reports it: cells_x across the finger, cells_y along.
struct MatrixSize {
  std::uint16_t cells_x = 0;
  std::uint16_t cells_y = 0;
};

/// Where each matrix's texels sit in a frame.
class SensorLayout {
 public:
  /// The SDH2's: proximal 6×14 and distal 6×13 on fingers 0, 1, 2, 486 texels.
  SensorLayout();

  /// Replaces the layout; returns false (and keeps the old one) when there are no matrices,
  /// more than kMaxMatrices, an empty matrix, or more than kMaxTexels texels in all.
  bool assign(std::span<const MatrixSize> matrices);

  std::size_t matrix_count() const { return matrix_count_; }
  std::size_t texel_count() const { return texel_count_; }
  /// The size of matrix `m`; all zero when `m` is not below matrix_count().
  MatrixSize size(std::size_t m) const { return m < matrix_count_ ? sizes_[m] : MatrixSize{}; }
  /// Index of matrix `m`'s first texel in a frame; `m` below matrix_count().
  std::size_t texel_offset(std::size_t m) const { return offsets_[m]; }
  /// Index of texel (x, y) of matrix `m` in a frame; arguments within the matrix.
  std::size_t texel_index(std::size_t m, std::size_t x, std::size_t y) const {
    return offsets_[m] + y * sizes_[m].cells_x + x;
  }

 private:
  std::array<MatrixSize, kMaxMatrices> sizes_{};
  std::array<std::size_t, kMaxMatrices> offsets_{};
  std::size_t matrix_count_ = 0;
  std::size_t texel_count_ = 0;
};

struct TactileFrame {
  std::uint32_t timestamp_ms = 0;                  ///< the controller's clock
  std::uint8_t flags = 0;                          ///< as received; bit 0 says how the data was encoded
  std::array<std::uint16_t, kMaxTexels> texels{};  ///< the first layout.texel_count() are valid
};

/// Matrix `m`'s texels, row by row (y·cells_x + x); empty when `m` is not in the layout. With the
/// SDH2's layout the distal pads are 6 wide and 13 long, row 0 at the tip: sdh::PadLayout's
/// index order, ready for sdh::process_pad.
std::span<const std::uint16_t> matrix_texels(const TactileFrame& frame, const SensorLayout& layout, std::size_t m);

enum class FrameError : std::uint8_t {
  none,
  too_short,            ///< fewer than the 5 bytes of timestamp and flags
  raw_wrong_length,     ///< raw data is not 2 bytes per texel of the layout
  rle_odd_length,       ///< RLE data ends in half a unit
  rle_too_few_texels,   ///< the runs add up to fewer texels than the layout has
  rle_too_many_texels,  ///< ... or to more
};

const char* frame_error_name(FrameError error);

/// Decodes a frame payload for `layout` into `out`. On an error `out`'s texels are partly
/// overwritten: decode into a spare frame to keep the last good one. A unit with count 0 adds no
/// texels and is accepted, as the library's decoder does; flag bits other than RLE are ignored.
FrameError decode_frame(std::span<const std::uint8_t> payload, const SensorLayout& layout, TactileFrame& out);

enum class FrameEncoding : std::uint8_t { raw, rle };

/// Bytes needed to encode `texels` (raw: always 5 + 2 per texel; RLE: depends on the runs).
std::size_t encoded_frame_size(std::span<const std::uint16_t> texels, FrameEncoding encoding);

/// Writes a frame payload into the front of `out`; returns its size, or 0 when a texel exceeds
/// kMaxFrameTexelValue or `out` is too small. RLE splits runs longer than 15 and never emits count 0.
std::size_t encode_frame(std::uint32_t timestamp_ms, std::span<const std::uint16_t> texels, FrameEncoding encoding,
                         std::span<std::uint8_t> out);

}  // namespace sdh::dsacon
