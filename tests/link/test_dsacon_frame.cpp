// SPDX-License-Identifier: Apache-2.0
// Full-frame payloads: raw and run-length encoded texels, the sensor layout, and the encoder the
// emulator uses. Byte strings written by hand from the protocol reference.
#include "sdh/link/dsacon_frame.hpp"

#include "test_dsacon_support.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace sdh::dsacon;
using namespace dsacon_test;

namespace {

// One 2×2 matrix: four texels keep hand-written frames short.
SensorLayout tiny_layout() {
  SensorLayout layout;
  const std::array<MatrixSize, 1> sizes{{{2, 2}}};
  REQUIRE(layout.assign(sizes));
  return layout;
}

// Timestamp 0x01020304, then flags and data.
const Bytes kRaw4 = hex("04 03 02 01 00 0a 00 0b 00 ff 0f 00 00");  // 10, 11, 4095, 0
const Bytes kRle4 = hex("04 03 02 01 01 05 30 23 11");              // 3 × 5, 1 × 0x123

// The SDH2's 486 texels in RLE, all 0 but texel 104 = 1000 (matrix 1, x 2, y 3) and texel 485 =
// 4095 (matrix 5's last); timestamp 123456 ms.
const Bytes kSdh2Rle =
    hex("40 e2 01 00 01"
        " 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 e0"  // 6 × 15 + 14 = 104 zeros
        " e8 13"                                      // 1 × 1000
        " 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0"
        " 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0 00 f0"  // 25 × 15
        " 00 50"                                                                    // + 5 = 380 zeros
        " ff 1f");                                                                  // 1 × 4095

std::vector<std::uint16_t> decoded(const TactileFrame& frame, std::size_t count) {
  return {frame.texels.begin(), frame.texels.begin() + static_cast<std::ptrdiff_t>(count)};
}

Bytes encoded(std::uint32_t timestamp_ms, std::span<const std::uint16_t> texels, FrameEncoding encoding) {
  Bytes out(kMaxPayloadBytes);
  const std::size_t n = encode_frame(timestamp_ms, texels, encoding, out);
  out.resize(n);
  return out;
}

}  // namespace

TEST_CASE("the SDH2 layout: six matrices, proximal 6x14 and distal 6x13, 486 texels", "[dsacon][frame]") {
  const SensorLayout layout;
  REQUIRE(layout.matrix_count() == 6);
  CHECK(layout.texel_count() == 486);
  const std::array<std::size_t, 6> offsets{0, 84, 162, 246, 324, 408};
  for (std::size_t m = 0; m < 6; ++m) {
    CHECK(layout.texel_offset(m) == offsets[m]);
    CHECK(layout.size(m).cells_x == 6);
    CHECK(layout.size(m).cells_y == (m % 2 == 0 ? 14 : 13));
  }
  CHECK(matrix_index(0, Part::proximal) == 0);
  CHECK(matrix_index(0, Part::distal) == 1);
  CHECK(matrix_index(2, Part::distal) == 5);
  CHECK(layout.texel_index(1, 2, 3) == 84 + 3 * 6 + 2);
  CHECK(layout.size(6).cells_x == 0);
}

TEST_CASE("a layout is refused when empty, too large or with an empty matrix, and the old one kept",
          "[dsacon][frame]") {
  SensorLayout layout;
  CHECK_FALSE(layout.assign({}));
  const std::array<MatrixSize, 7> seven{};
  CHECK_FALSE(layout.assign(seven));
  const std::array<MatrixSize, 2> empty_matrix{{{6, 13}, {0, 13}}};
  CHECK_FALSE(layout.assign(empty_matrix));
  const std::array<MatrixSize, 6> too_many_texels{{{6, 14}, {6, 14}, {6, 14}, {6, 14}, {6, 14}, {6, 14}}};  // 504
  CHECK_FALSE(layout.assign(too_many_texels));
  CHECK(layout.texel_count() == 486);
  CHECK(layout.matrix_count() == 6);
  const std::array<MatrixSize, 2> two{{{3, 4}, {5, 2}}};
  REQUIRE(layout.assign(two));
  CHECK(layout.matrix_count() == 2);
  CHECK(layout.texel_count() == 22);
  CHECK(layout.texel_offset(1) == 12);
  CHECK(layout.size(2).cells_y == 0);
}

TEST_CASE("a raw frame decodes one little-endian u16 per texel", "[dsacon][frame]") {
  TactileFrame frame;
  REQUIRE(decode_frame(kRaw4, tiny_layout(), frame) == FrameError::none);
  CHECK(frame.timestamp_ms == 0x01020304u);
  CHECK(frame.flags == 0);
  CHECK(decoded(frame, 4) == std::vector<std::uint16_t>{10, 11, 4095, 0});
}

TEST_CASE("an RLE frame decodes value and count from each unit", "[dsacon][frame]") {
  TactileFrame frame;
  REQUIRE(decode_frame(kRle4, tiny_layout(), frame) == FrameError::none);
  CHECK(frame.timestamp_ms == 0x01020304u);
  CHECK(frame.flags == 0x01);
  CHECK(decoded(frame, 4) == std::vector<std::uint16_t>{5, 5, 5, 0x123});
}

TEST_CASE("RLE units of count 0 add nothing, as in the library", "[dsacon][frame]") {
  TactileFrame frame;
  REQUIRE(decode_frame(hex("04 03 02 01 01 00 00 05 30 ff 0f 23 11"), tiny_layout(), frame) == FrameError::none);
  CHECK(decoded(frame, 4) == std::vector<std::uint16_t>{5, 5, 5, 0x123});
}

TEST_CASE("flag bits other than RLE are ignored", "[dsacon][frame]") {
  TactileFrame frame;
  REQUIRE(decode_frame(hex("04 03 02 01 80 0a 00 0b 00 ff 0f 00 00"), tiny_layout(), frame) == FrameError::none);
  CHECK(decoded(frame, 4) == std::vector<std::uint16_t>{10, 11, 4095, 0});
  CHECK(frame.flags == 0x80);
}

TEST_CASE("malformed frames are rejected with their reason", "[dsacon][frame]") {
  const SensorLayout layout = tiny_layout();
  TactileFrame frame;
  CHECK(decode_frame(hex("01 02 03 04"), layout, frame) == FrameError::too_short);
  CHECK(decode_frame({}, layout, frame) == FrameError::too_short);
  CHECK(decode_frame(hex("04 03 02 01 00 0a 00 0b 00 ff 0f"), layout, frame) == FrameError::raw_wrong_length);
  CHECK(decode_frame(hex("04 03 02 01 00 0a 00 0b 00 ff 0f 00 00 00 00"), layout, frame) ==
        FrameError::raw_wrong_length);
  CHECK(decode_frame(hex("04 03 02 01 00 0a 00 0b 00 ff 0f 00"), layout, frame) == FrameError::raw_wrong_length);
  CHECK(decode_frame(hex("04 03 02 01 01 05 30"), layout, frame) == FrameError::rle_too_few_texels);
  CHECK(decode_frame(hex("04 03 02 01 01"), layout, frame) == FrameError::rle_too_few_texels);
  CHECK(decode_frame(hex("04 03 02 01 01 05 30 23 21"), layout, frame) == FrameError::rle_too_many_texels);
  CHECK(decode_frame(hex("04 03 02 01 01 05 f0"), layout, frame) == FrameError::rle_too_many_texels);
  CHECK(decode_frame(hex("04 03 02 01 01 05 30 23 11 00"), layout, frame) == FrameError::rle_odd_length);
  CHECK(std::string_view(frame_error_name(FrameError::rle_too_many_texels)) == "rle_too_many_texels");
}

TEST_CASE("a hand-written SDH2 RLE frame: the fingertip texels land in matrices 1 and 5", "[dsacon][frame]") {
  const SensorLayout layout;
  TactileFrame frame;
  REQUIRE(decode_frame(kSdh2Rle, layout, frame) == FrameError::none);
  CHECK(frame.timestamp_ms == 123456u);
  const auto distal0 = matrix_texels(frame, layout, matrix_index(0, Part::distal));
  const auto distal2 = matrix_texels(frame, layout, matrix_index(2, Part::distal));
  REQUIRE(distal0.size() == 78);
  REQUIRE(distal2.size() == 78);
  // The span's order is sdh::PadLayout's (row·cols + col, row 0 at the tip).
  CHECK(distal0.size() == static_cast<std::size_t>(sdh::HandGeometry{}.distal_pad.texel_count()));
  CHECK(distal0[3 * 6 + 2] == 1000);
  CHECK(distal2[12 * 6 + 5] == 4095);
  std::size_t nonzero = 0;
  for (std::size_t i = 0; i < 486; ++i) nonzero += frame.texels[i] != 0;
  CHECK(nonzero == 2);
  CHECK(matrix_texels(frame, layout, 0).size() == 84);
  CHECK(matrix_texels(frame, layout, 6).empty());
}

TEST_CASE("a raw SDH2 frame: texel index = offset + y * cells_x + x", "[dsacon][frame]") {
  Bytes payload = hex("0d f0 fe ca 00");
  for (unsigned i = 0; i < 486; ++i) {
    payload.push_back(static_cast<std::uint8_t>(i & 0xFF));
    payload.push_back(static_cast<std::uint8_t>(i >> 8));
  }
  const SensorLayout layout;
  TactileFrame frame;
  REQUIRE(decode_frame(payload, layout, frame) == FrameError::none);
  CHECK(frame.timestamp_ms == 0xCAFEF00Du);
  CHECK(matrix_texels(frame, layout, 1)[0] == 84);
  CHECK(matrix_texels(frame, layout, 5)[0] == 408);
  CHECK(frame.texels[layout.texel_index(3, 4, 10)] == 246 + 10 * 6 + 4);
  payload.pop_back();
  CHECK(decode_frame(payload, layout, frame) == FrameError::raw_wrong_length);
}

TEST_CASE("the raw encoder writes the reference bytes", "[dsacon][frame]") {
  const std::vector<std::uint16_t> texels{10, 11, 4095, 0};
  CHECK(encoded(0x01020304, texels, FrameEncoding::raw) == kRaw4);
  CHECK(encoded_frame_size(texels, FrameEncoding::raw) == 13);
}

TEST_CASE("the RLE encoder writes maximal runs", "[dsacon][frame]") {
  const std::vector<std::uint16_t> texels{5, 5, 5, 0x123};
  CHECK(encoded(0x01020304, texels, FrameEncoding::rle) == kRle4);
  CHECK(encoded_frame_size(texels, FrameEncoding::rle) == 9);
}

TEST_CASE("the RLE encoder splits runs longer than 15 and never writes count 0", "[dsacon][frame]") {
  CHECK(encoded(0, std::vector<std::uint16_t>(15, 7), FrameEncoding::rle) == hex("00 00 00 00 01 07 f0"));
  CHECK(encoded(0, std::vector<std::uint16_t>(16, 7), FrameEncoding::rle) == hex("00 00 00 00 01 07 f0 07 10"));
  CHECK(encoded(0, std::vector<std::uint16_t>(30, 7), FrameEncoding::rle) == hex("00 00 00 00 01 07 f0 07 f0"));
  CHECK(encoded(0, std::vector<std::uint16_t>(31, 7), FrameEncoding::rle) == hex("00 00 00 00 01 07 f0 07 f0 07 10"));
  CHECK(encoded(0, {}, FrameEncoding::rle) == hex("00 00 00 00 01"));
}

TEST_CASE("the RLE encoder reproduces the hand-written SDH2 frame", "[dsacon][frame]") {
  std::vector<std::uint16_t> texels(486, 0);
  texels[104] = 1000;
  texels[485] = 4095;
  CHECK(encoded(123456, texels, FrameEncoding::rle) == kSdh2Rle);
}

TEST_CASE("the encoders refuse texels above 12 bits and a too small buffer", "[dsacon][frame]") {
  const std::vector<std::uint16_t> texels{1, 4096};
  std::array<std::uint8_t, 64> out{};
  CHECK(encode_frame(0, texels, FrameEncoding::raw, out) == 0);
  CHECK(encode_frame(0, texels, FrameEncoding::rle, out) == 0);
  const std::vector<std::uint16_t> fine{1, 2, 3};
  CHECK(encode_frame(0, fine, FrameEncoding::raw, std::span(out).first(10)) == 0);  // needs 11
  CHECK(encode_frame(0, fine, FrameEncoding::raw, std::span(out).first(11)) == 11);
  CHECK(encode_frame(0, fine, FrameEncoding::rle, std::span(out).first(10)) == 0);
}

TEST_CASE("random frames survive encoding and decoding, both ways", "[dsacon][frame]") {
  const SensorLayout layout;
  std::mt19937 rng(11);
  // Few distinct values make long runs; many make RLE as long as raw.
  for (const int distinct : {1, 3, 4096}) {
    std::uniform_int_distribution<int> value(0, distinct - 1);
    for (int n = 0; n < 50; ++n) {
      std::vector<std::uint16_t> texels(486);
      for (auto& t : texels) t = static_cast<std::uint16_t>(value(rng) * (4095 / std::max(1, distinct - 1)));
      for (const FrameEncoding encoding : {FrameEncoding::raw, FrameEncoding::rle}) {
        const Bytes payload = encoded(static_cast<std::uint32_t>(n), texels, encoding);
        REQUIRE(payload.size() == encoded_frame_size(texels, encoding));
        REQUIRE(payload.size() <= kMaxPayloadBytes);
        TactileFrame frame;
        REQUIRE(decode_frame(payload, layout, frame) == FrameError::none);
        CHECK(decoded(frame, 486) == texels);
        CHECK(frame.timestamp_ms == static_cast<std::uint32_t>(n));
      }
    }
  }
}
