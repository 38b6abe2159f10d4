// SPDX-License-Identifier: Apache-2.0
// Request packets, byte for byte as written by hand from the protocol reference and the library's
// layouts (CRCs computed independently with python3), and their payload decoders.
#include "sdh/link/dsacon_commands.hpp"

#include "test_dsacon_support.hpp"

#include <catch2/catch.hpp>

#include <limits>

using namespace sdh::dsacon;
using namespace dsacon_test;
using Catch::Detail::Approx;

namespace {
Bytes bytes_of(const RequestPacket& packet) { return Bytes(packet.view().begin(), packet.view().end()); }
}  // namespace

TEST_CASE("stop push mode is the reference's packet: acquisition off, RLE on, rate 0", "[dsacon][commands]") {
  CHECK(bytes_of(request_stop_acquisition()) == hex("aa aa aa 03 03 00 01 00 00 2f 6a"));
}

TEST_CASE("queries without payload carry no CRC", "[dsacon][commands]") {
  CHECK(bytes_of(request_controller_info()) == hex("aa aa aa 01 00 00"));
  CHECK(bytes_of(request_sensor_info()) == hex("aa aa aa 02 00 00"));
  CHECK(bytes_of(request_controller_state()) == hex("aa aa aa 0a 00 00"));
  CHECK(bytes_of(request_controller_features()) == hex("aa aa aa 10 00 00"));
}

TEST_CASE("matrix info, read sensitivity and read threshold carry the matrix number", "[dsacon][commands]") {
  CHECK(bytes_of(request_matrix_info(0)) == hex("aa aa aa 0b 01 00 00 cb fb"));
  CHECK(bytes_of(request_matrix_info(3)) == hex("aa aa aa 0b 01 00 03 a8 cb"));
  CHECK(bytes_of(request_read_sensitivity(5)) == hex("aa aa aa 12 01 00 05 2a 8b"));
  CHECK(bytes_of(request_read_threshold(4)) == hex("aa aa aa 14 01 00 04 87 81"));
}

TEST_CASE("configure acquisition: bit 7 on, bit 6 single shot, bit 0 RLE, then the rate", "[dsacon][commands]") {
  CHECK(bytes_of(request_configure_acquisition({true, false, true, 1})) == hex("aa aa aa 03 03 00 81 01 00 7c 5c"));
  CHECK(bytes_of(request_configure_acquisition({true, false, false, 30})) == hex("aa aa aa 03 03 00 80 1e 00 8e 1c"));
  CHECK(bytes_of(request_configure_acquisition({true, true, true, 0})) == hex("aa aa aa 03 03 00 c1 00 00 3e f9"));
}

TEST_CASE("set sensitivity: flags, matrix, float32", "[dsacon][commands]") {
  // Persistent (bit 7) and all matrices (bit 1); 0.5f = 0x3F000000.
  const auto packet = request_set_sensitivity({{true, true, false}, 1, 0.5f});
  REQUIRE(packet);
  CHECK(bytes_of(*packet) == hex("aa aa aa 0f 06 00 82 01 00 00 00 3f eb 70"));
  CHECK(request_set_sensitivity({{}, 0, 0.0f}));
  CHECK(request_set_sensitivity({{}, 0, 1.0f}));
  CHECK_FALSE(request_set_sensitivity({{}, 0, 1.01f}));
  CHECK_FALSE(request_set_sensitivity({{}, 0, -0.01f}));
  CHECK_FALSE(request_set_sensitivity({{}, 0, std::numeric_limits<float>::quiet_NaN()}));
}

TEST_CASE("set threshold: flags, matrix, u16 up to 4095", "[dsacon][commands]") {
  // Reset to factory (bit 0), matrix 2, 4095.
  const auto packet = request_set_threshold({{false, false, true}, 2, 4095});
  REQUIRE(packet);
  CHECK(bytes_of(*packet) == hex("aa aa aa 13 04 00 01 02 ff 0f 63 1e"));
  CHECK_FALSE(request_set_threshold({{}, 2, 4096}));
}

TEST_CASE("setting flags: bit 7 persistent, bit 1 all matrices, bit 0 reset", "[dsacon][commands]") {
  CHECK(setting_flags_byte({true, false, false}) == 0x80);
  CHECK(setting_flags_byte({false, true, false}) == 0x02);
  CHECK(setting_flags_byte({false, false, true}) == 0x01);
  const SettingFlags all = decode_setting_flags(0x83);
  CHECK((all.persistent && all.all_matrices && all.reset_to_factory));
  const SettingFlags none = decode_setting_flags(0x7C);
  CHECK_FALSE((none.persistent || none.all_matrices || none.reset_to_factory));
}

TEST_CASE("the controller side decodes request payloads and refuses wrong lengths", "[dsacon][commands]") {
  const auto config = decode_configure_acquisition(hex("c1 1e 00"));
  REQUIRE(config);
  CHECK(config->acquire);
  CHECK(config->single_shot);
  CHECK(config->rle);
  CHECK(config->rate == 30);
  const auto stop = decode_configure_acquisition(hex("01 00 00"));
  REQUIRE(stop);
  CHECK_FALSE(stop->acquire);
  CHECK_FALSE(decode_configure_acquisition(hex("81 01")));

  CHECK(decode_matrix_number(hex("05")) == std::optional<std::uint8_t>(5));
  CHECK_FALSE(decode_matrix_number(hex("05 00")));
  CHECK_FALSE(decode_matrix_number({}));

  const auto sensitivity = decode_set_sensitivity(hex("82 01 00 00 00 3f"));
  REQUIRE(sensitivity);
  CHECK(sensitivity->flags.persistent);
  CHECK(sensitivity->flags.all_matrices);
  CHECK(sensitivity->matrix == 1);
  CHECK(sensitivity->sensitivity == Approx(0.5));
  CHECK_FALSE(decode_set_sensitivity(hex("82 01 00 00 00")));

  const auto threshold = decode_set_threshold(hex("01 02 ff 0f"));
  REQUIRE(threshold);
  CHECK(threshold->flags.reset_to_factory);
  CHECK(threshold->matrix == 2);
  CHECK(threshold->threshold == 4095);
  CHECK_FALSE(decode_set_threshold(hex("01 02 ff 0f 00")));
}
