// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/dsacon_frame.hpp"

#include "sdh/link/dsacon_bytes.hpp"

namespace sdh::dsacon {
namespace {

constexpr std::array<MatrixSize, kMaxMatrices> kSdh2Matrices{{
    {kPadCols, kProximalRows},
    {kPadCols, kDistalRows},
    {kPadCols, kProximalRows},
    {kPadCols, kDistalRows},
    {kPadCols, kProximalRows},
    {kPadCols, kDistalRows},
}};

// Calls emit(value, count) for each RLE unit of `texels`: maximal runs, split at kMaxRleRun.
template <class Emit>
void for_each_rle_unit(std::span<const std::uint16_t> texels, Emit&& emit) {
  std::size_t i = 0;
  while (i < texels.size()) {
    const std::uint16_t value = texels[i];
    unsigned count = 1;
    while (i + count < texels.size() && texels[i + count] == value && count < kMaxRleRun) ++count;
    emit(value, count);
    i += count;
  }
}

bool all_encodable(std::span<const std::uint16_t> texels) {
  for (const std::uint16_t value : texels)
    if (value > kMaxFrameTexelValue) return false;
  return true;
}

}  // namespace

SensorLayout::SensorLayout() { assign(kSdh2Matrices); }

bool SensorLayout::assign(std::span<const MatrixSize> matrices) {
  if (matrices.empty() || matrices.size() > kMaxMatrices) return false;
  std::size_t total = 0;
  for (const MatrixSize& matrix : matrices) {
    if (matrix.cells_x == 0 || matrix.cells_y == 0) return false;
    total += std::size_t{matrix.cells_x} * matrix.cells_y;
  }
  if (total > kMaxTexels) return false;

  sizes_ = {};
  offsets_ = {};
  std::size_t offset = 0;
  for (std::size_t m = 0; m < matrices.size(); ++m) {
    sizes_[m] = matrices[m];
    offsets_[m] = offset;
    offset += std::size_t{matrices[m].cells_x} * matrices[m].cells_y;
  }
  matrix_count_ = matrices.size();
  texel_count_ = total;
  return true;
}

std::span<const std::uint16_t> matrix_texels(const TactileFrame& frame, const SensorLayout& layout, std::size_t m) {
  if (m >= layout.matrix_count()) return {};
  const MatrixSize size = layout.size(m);
  return std::span<const std::uint16_t>(frame.texels)
      .subspan(layout.texel_offset(m), std::size_t{size.cells_x} * size.cells_y);
}

const char* frame_error_name(FrameError error) {
  switch (error) {
    case FrameError::none: return "none";
    case FrameError::too_short: return "too_short";
    case FrameError::raw_wrong_length: return "raw_wrong_length";
    case FrameError::rle_odd_length: return "rle_odd_length";
    case FrameError::rle_too_few_texels: return "rle_too_few_texels";
    case FrameError::rle_too_many_texels: return "rle_too_many_texels";
  }
  return "unknown";
}

FrameError decode_frame(std::span<const std::uint8_t> payload, const SensorLayout& layout, TactileFrame& out) {
  if (payload.size() < kFrameHeaderBytes) return FrameError::too_short;
  const std::span<const std::uint8_t> data = payload.subspan(kFrameHeaderBytes);
  const std::size_t texel_count = layout.texel_count();
  const bool rle = (payload[4] & kFrameFlagRle) != 0;

  if (!rle) {
    if (data.size() != 2 * texel_count) return FrameError::raw_wrong_length;
    for (std::size_t i = 0; i < texel_count; ++i) out.texels[i] = get_u16(data, 2 * i);
  } else {
    // The library drops a trailing odd byte silently; here it marks the frame as damaged.
    if (data.size() % 2 != 0) return FrameError::rle_odd_length;
    std::size_t decoded = 0;
    for (std::size_t at = 0; at < data.size(); at += 2) {
      const std::uint16_t unit = get_u16(data, at);
      const std::size_t count = unit >> 12;
      if (count > texel_count - decoded) return FrameError::rle_too_many_texels;
      for (std::size_t i = 0; i < count; ++i)
        out.texels[decoded + i] = static_cast<std::uint16_t>(unit & kMaxFrameTexelValue);
      decoded += count;
    }
    if (decoded != texel_count) return FrameError::rle_too_few_texels;
  }
  out.timestamp_ms = get_u32(payload, 0);
  out.flags = payload[4];
  return FrameError::none;
}

std::size_t encoded_frame_size(std::span<const std::uint16_t> texels, FrameEncoding encoding) {
  if (encoding == FrameEncoding::raw) return kFrameHeaderBytes + 2 * texels.size();
  std::size_t units = 0;
  for_each_rle_unit(texels, [&](std::uint16_t, unsigned) { ++units; });
  return kFrameHeaderBytes + 2 * units;
}

std::size_t encode_frame(std::uint32_t timestamp_ms, std::span<const std::uint16_t> texels, FrameEncoding encoding,
                         std::span<std::uint8_t> out) {
  const std::size_t size = encoded_frame_size(texels, encoding);
  if (!all_encodable(texels) || out.size() < size) return 0;
  put_u32(out, 0, timestamp_ms);
  out[4] = encoding == FrameEncoding::rle ? kFrameFlagRle : 0;
  std::size_t at = kFrameHeaderBytes;
  if (encoding == FrameEncoding::raw) {
    for (const std::uint16_t value : texels) {
      put_u16(out, at, value);
      at += 2;
    }
  } else {
    for_each_rle_unit(texels, [&](std::uint16_t value, unsigned count) {
      put_u16(out, at, static_cast<std::uint16_t>((count << 12) | value));
      at += 2;
    });
  }
  return size;
}

}  // namespace sdh::dsacon
