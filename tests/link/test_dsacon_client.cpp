// SPDX-License-Identifier: Apache-2.0
// The host-side bring-up and streaming client against a scripted fake DSACON32m on a MemoryPipe.
#include "sdh/link/dsacon_client.hpp"

#include "test_dsacon_fake.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <string_view>

using namespace sdh::dsacon;
using namespace dsacon_test;
using Catch::Detail::Approx;

namespace {

std::vector<std::uint8_t> commands_of(const std::vector<Request>& requests) {
  std::vector<std::uint8_t> out;
  for (const Request& r : requests) out.push_back(r.packet.command);
  return out;
}

}  // namespace

TEST_CASE("bring-up against a healthy controller, in the library's order", "[dsacon][client]") {
  Rig rig;
  REQUIRE(rig.streaming(5.0));
  const std::vector<Request>& requests = rig.hand.requests;
  REQUIRE(requests.size() == 10);
  CHECK(requests[0].packet == Parsed{0x03, hex("01 00 00")});
  CHECK(requests[1].packet == Parsed{0x01, {}});
  CHECK(requests[2].packet == Parsed{0x02, {}});
  for (std::uint8_t m = 0; m < 6; ++m) CHECK(requests[3 + m].packet == Parsed{0x0B, Bytes{m}});
  CHECK(requests[9].packet == Parsed{0x03, hex("81 01 00")});
  // The input is flushed for a second between stopping push mode and the first query.
  CHECK(requests[1].time_s - requests[0].time_s >= 1.0);
  CHECK(requests[1].time_s - requests[0].time_s < 1.1);

  CHECK(rig.client.controller_info().serial_no == kSerial);
  CHECK(rig.client.controller_info().sw_version == 288);
  CHECK(rig.client.sensor_info().nb_matrices == 6);
  CHECK(rig.client.matrix_info(5).cells_y == 13);
  CHECK(rig.client.layout().texel_count() == 486);
  CHECK(rig.client.counters().retries == 0);
  CHECK(rig.client.counters().timeouts == 0);
  CHECK(rig.client.failure() == ClientFailure::none);
}

TEST_CASE("configured thresholds are set matrix by matrix, not persistently, before acquisition", "[dsacon][client]") {
  ClientConfig config;
  config.thresholds = std::array<std::uint16_t, kMaxMatrices>{4095, 80, 4095, 4095, 4095, 75};
  Rig rig(config);
  REQUIRE(rig.streaming(5.0));
  const std::vector<Request>& requests = rig.hand.requests;
  REQUIRE(requests.size() == 16);
  // After the six matrix infos: matrix 0 to 4095, flags 0 (one matrix, not persistent).
  CHECK(requests[9].packet == Parsed{0x13, hex("00 00 ff 0f")});
  CHECK(requests[10].packet == Parsed{0x13, hex("00 01 50 00")});
  CHECK(requests[15].packet == Parsed{0x03, hex("81 01 00")});
  REQUIRE(rig.hand.thresholds.size() == 6);
  CHECK(rig.hand.thresholds.at(5).threshold == 75);
  CHECK(rig.hand.thresholds.at(2).threshold == 4095);
  CHECK_FALSE(rig.hand.thresholds.at(1).flags.persistent);
  CHECK(rig.client.counters().threshold_refusals == 0);
}

TEST_CASE("a controller that refuses a threshold streams at its own thresholds", "[dsacon][client]") {
  ClientConfig config;
  config.thresholds = std::array<std::uint16_t, kMaxMatrices>{80, 80, 80, 80, 80, 80};
  Rig rig(config);
  rig.hand.error_replies[0x13] = error_code_value(ErrorCode::cmd_unknown);
  REQUIRE(rig.streaming(5.0));
  // One refusal is enough to know: the others are not tried, nor is the refused one again.
  CHECK(rig.hand.count(Command::set_threshold) == 1);
  CHECK(rig.client.counters().threshold_refusals == 1);
  CHECK(rig.client.counters().retries == 0);
  CHECK(rig.client.last_error_code() == error_code_value(ErrorCode::cmd_unknown));
  REQUIRE(rig.run_until([&] { return rig.client.latest_frame() != nullptr; }, rig.now_s + 1.0));
}

TEST_CASE("streaming keeps the latest frame with its timestamp and age", "[dsacon][client]") {
  Rig rig;
  REQUIRE(rig.run_until([&] { return rig.client.state() == ClientState::starting_acquisition; }, 5.0));
  CHECK(rig.client.latest_frame() == nullptr);
  CHECK(rig.client.frame_age_s(rig.now_s) == std::numeric_limits<double>::infinity());
  REQUIRE(rig.streaming(5.0));
  rig.run_until([] { return false; }, rig.now_s + 1.0);
  const TactileFrame* frame = rig.client.latest_frame();
  REQUIRE(frame != nullptr);
  CHECK(rig.client.counters().frames >= 20);  // 30 fps on a 10 ms tick
  CHECK(rig.client.counters().invalid_frames == 0);
  CHECK(frame->timestamp_ms == rig.hand.last_timestamp_ms);
  CHECK(std::vector<std::uint16_t>(frame->texels.begin(), frame->texels.end()) == rig.hand.last_texels);
  const double received_s = rig.client.frame_received_s();
  CHECK(rig.client.frame_age_s(received_s + 0.25) == Approx(0.25));
  const auto distal = matrix_texels(*frame, rig.client.layout(), matrix_index(2, Part::distal));
  REQUIRE(distal.size() == 78);
  CHECK(distal[0] == rig.hand.last_texels[408]);
}

TEST_CASE("after power-up: silent for 8 s, the terminal query ESC 5n three times, stop push retried",
          "[dsacon][client]") {
  Rig rig;
  rig.hand.ready_at_s = 8.0;
  rig.hand.escape_at_s = {7.0, 7.4, 7.8};
  REQUIRE(rig.streaming(16.0));
  // Tries at 0, 3, 6 s go unanswered; the one at 9 s is.
  CHECK(rig.hand.count(Command::configure_acquisition) == 4 + 1);
  CHECK(rig.client.counters().timeouts == 3);
  CHECK(rig.client.counters().retries == 3);
  CHECK(rig.client.parser_counters().garbage_bytes == 12);
  CHECK(rig.client.parser_counters().packets >= 9);
}

TEST_CASE("the stop push tries are bounded", "[dsacon][client]") {
  Rig rig;
  rig.hand.ready_at_s = 100.0;
  REQUIRE(rig.failed(20.0));
  CHECK(rig.client.failure() == ClientFailure::no_reply);
  CHECK(rig.client.failed_in() == ClientState::stopping_push);
  CHECK(rig.hand.count(Command::configure_acquisition) == 4);
  CHECK(rig.now_s == Approx(12.0).margin(0.05));
}

TEST_CASE("push frames interleaving with every reply are skipped", "[dsacon][client]") {
  Rig rig;
  rig.hand.pushing = true;  // left running by a previous process
  rig.hand.floods = true;   // and a firmware that does not stop
  REQUIRE(rig.streaming(5.0));
  CHECK(rig.client.counters().skipped_frames >= 9);
  CHECK(rig.client.counters().unexpected_packets == 0);
  CHECK(rig.client.counters().retries == 0);
  CHECK(rig.client.counters().flushed_bytes > 0);
  rig.run_until([] { return false; }, rig.now_s + 0.5);
  CHECK(rig.client.counters().frames > 0);
  CHECK(rig.client.counters().invalid_frames == 0);
}

TEST_CASE("E_CMD_PENDING restarts the reply timeout until the reply comes", "[dsacon][client]") {
  Rig rig;
  // Two pending replies 0.8 s apart, the real one 1.6 s after the request: later than the 1 s
  // reply timeout, so only the restarts keep the request alive.
  rig.hand.pending_replies[command_byte(Command::sensor_info)] = 2;
  rig.hand.pending_replies[command_byte(Command::configure_acquisition)] = 1;
  REQUIRE(rig.streaming(8.0));
  CHECK(rig.client.counters().pending_replies == 3);
  CHECK(rig.client.counters().timeouts == 0);
  CHECK(rig.client.counters().retries == 0);
  CHECK(rig.hand.count(Command::sensor_info) == 1);
}

TEST_CASE("too many E_CMD_PENDING replies count as a failed try", "[dsacon][client]") {
  ClientConfig config;
  config.max_pending_replies = 1;
  Rig rig(config);
  rig.hand.pending_interval_s = 0.1;
  rig.hand.pending_replies[command_byte(Command::controller_info)] = 3;
  REQUIRE(rig.streaming(8.0));
  CHECK(rig.client.counters().pending_replies == 2);
  CHECK(rig.client.counters().retries == 1);
  CHECK(rig.hand.count(Command::controller_info) == 2);
}

TEST_CASE("a lost reply is asked for again after the timeout", "[dsacon][client]") {
  Rig rig;
  rig.hand.drop_replies[command_byte(Command::sensor_info)] = 1;
  REQUIRE(rig.streaming(8.0));
  CHECK(rig.client.counters().timeouts == 1);
  CHECK(rig.client.counters().retries == 1);
  REQUIRE(rig.hand.count(Command::sensor_info) == 2);
  std::vector<double> at;
  for (const Request& r : rig.hand.requests)
    if (r.packet.command == command_byte(Command::sensor_info)) at.push_back(r.time_s);
  CHECK(at[1] - at[0] == Approx(1.0).margin(0.025));
}

TEST_CASE("a reply with a bad CRC is dropped and asked for again", "[dsacon][client]") {
  Rig rig;
  rig.hand.corrupt_replies[command_byte(Command::matrix_info)] = 1;
  REQUIRE(rig.streaming(8.0));
  CHECK(rig.client.parser_counters().crc_errors == 1);
  CHECK(rig.client.counters().retries == 1);
  CHECK(rig.hand.count(Command::matrix_info) == 7);
  CHECK(rig.client.layout().texel_count() == 486);
}

TEST_CASE("a reply of the wrong length is asked for again", "[dsacon][client]") {
  Rig rig;
  rig.hand.wrong_length_replies[command_byte(Command::controller_info)] = 1;  // 19 bytes
  REQUIRE(rig.streaming(8.0));
  CHECK(rig.client.counters().bad_replies == 1);
  CHECK(rig.client.counters().retries == 1);
  CHECK(rig.client.counters().timeouts == 0);
  CHECK(rig.hand.count(Command::controller_info) == 2);
}

TEST_CASE("garbage around replies is skipped", "[dsacon][client]") {
  Rig rig;
  rig.hand.before_reply[command_byte(Command::controller_info)] = hex("1b 5b 35 6e 00 aa aa 01 aa 55 ff");
  rig.hand.after_reply[command_byte(Command::sensor_info)] = hex("aa aa aa 05 ff ff 12 34");
  rig.hand.before_reply[command_byte(Command::matrix_info)] = hex("aa aa aa 00 0a 00 01 02");  // a broken candidate
  REQUIRE(rig.streaming(8.0));
  CHECK(rig.client.counters().retries == 0);
  CHECK(rig.client.parser_counters().bad_lengths == 1);
  CHECK(rig.client.parser_counters().crc_errors == 1);
  CHECK(rig.client.parser_counters().garbage_bytes == 11 + 8 + 8);
}

TEST_CASE("a reply hidden behind a truncated frame is found at the timeout, not asked for again", "[dsacon][client]") {
  Rig rig;
  // The start of a raw full frame (977 bytes declared), then the reply: the parser waits for the
  // rest of the frame until the reply timeout gives it up.
  rig.hand.before_reply[command_byte(Command::sensor_info)] = hex("aa aa aa 00 d1 03 01 02 03");
  REQUIRE(rig.streaming(8.0));
  CHECK(rig.client.parser_counters().truncated == 1);
  CHECK(rig.client.counters().timeouts == 0);
  CHECK(rig.client.counters().retries == 0);
  CHECK(rig.hand.count(Command::sensor_info) == 1);
}

TEST_CASE("unanswered queries fail after the bounded tries, and restart recovers", "[dsacon][client]") {
  Rig rig;
  rig.hand.drop_replies[command_byte(Command::controller_info)] = 4;
  REQUIRE(rig.failed(10.0));
  CHECK(rig.client.failure() == ClientFailure::no_reply);
  CHECK(rig.client.failed_in() == ClientState::querying_controller);
  CHECK(rig.hand.count(Command::controller_info) == 4);
  CHECK(rig.client.counters().timeouts == 4);
  CHECK(std::string_view(client_failure_name(rig.client.failure())) == "no_reply");
  CHECK(std::string_view(client_state_name(rig.client.failed_in())) == "querying_controller");

  rig.run_until([] { return false; }, rig.now_s + 1.0);
  CHECK(rig.client.state() == ClientState::failed);
  rig.client.restart();
  REQUIRE(rig.streaming(rig.now_s + 5.0));
  CHECK(rig.client.failure() == ClientFailure::none);
  rig.run_until([&] { return rig.client.latest_frame() != nullptr; }, rig.now_s + 1.0);
  CHECK(rig.client.latest_frame() != nullptr);
}

TEST_CASE("an error reply is retried, then reported with its code", "[dsacon][client]") {
  Rig rig;
  rig.hand.error_replies[command_byte(Command::sensor_info)] = error_code_value(ErrorCode::no_sensor);
  REQUIRE(rig.failed(10.0));
  CHECK(rig.client.failure() == ClientFailure::error_reply);
  CHECK(rig.client.failed_in() == ClientState::querying_sensor);
  CHECK(rig.client.last_error_code() == 2);
  CHECK(rig.client.counters().error_replies == 4);
  CHECK(rig.hand.count(Command::sensor_info) == 4);
}

TEST_CASE("a sensor the frame cannot hold is refused", "[dsacon][client]") {
  SECTION("more matrices than six") {
    Rig rig;
    rig.hand.nb_matrices = 7;
    REQUIRE(rig.failed(5.0));
    CHECK(rig.client.failure() == ClientFailure::unsupported_sensor);
    CHECK(rig.client.failed_in() == ClientState::querying_sensor);
  }
  SECTION("more texels than 486") {
    Rig rig;
    rig.hand.matrices = {{6, 14}, {6, 14}, {6, 14}, {6, 14}, {6, 14}, {6, 14}};
    REQUIRE(rig.failed(5.0));
    CHECK(rig.client.failure() == ClientFailure::unsupported_sensor);
    CHECK(rig.client.failed_in() == ClientState::querying_matrices);
  }
}

TEST_CASE("the layout comes from the matrix infos", "[dsacon][client]") {
  Rig rig;
  rig.hand.nb_matrices = 2;
  rig.hand.matrices = {{6, 13}, {4, 5}};
  REQUIRE(rig.streaming(5.0));
  CHECK(rig.hand.count(Command::matrix_info) == 2);
  CHECK(rig.client.layout().matrix_count() == 2);
  CHECK(rig.client.layout().texel_count() == 98);
  rig.run_until([&] { return rig.client.latest_frame() != nullptr; }, rig.now_s + 1.0);
  const TactileFrame* frame = rig.client.latest_frame();
  REQUIRE(frame != nullptr);
  const auto second = matrix_texels(*frame, rig.client.layout(), 1);
  REQUIRE(second.size() == 20);
  CHECK(std::vector<std::uint16_t>(second.begin(), second.end()) ==
        std::vector<std::uint16_t>(rig.hand.last_texels.begin() + 78, rig.hand.last_texels.end()));
}

TEST_CASE("an invalid frame while streaming is counted and the last good one kept", "[dsacon][client]") {
  Rig rig;
  REQUIRE(rig.streaming(5.0));
  rig.run_until([&] { return rig.client.latest_frame() != nullptr; }, rig.now_s + 1.0);
  REQUIRE(rig.client.latest_frame() != nullptr);
  const TactileFrame before = *rig.client.latest_frame();
  rig.hand.pushing = false;
  // 485 texels: one RLE unit short.
  std::vector<std::uint16_t> short_frame(485, 100);
  Bytes payload(kMaxPayloadBytes);
  payload.resize(encode_frame(999, short_frame, FrameEncoding::rle, payload));
  rig.hand.send(rig.hand.packet(0x00, payload));
  rig.tick();
  CHECK(rig.client.counters().invalid_frames == 1);
  CHECK(rig.client.last_frame_error() == FrameError::rle_too_few_texels);
  REQUIRE(rig.client.latest_frame() != nullptr);
  CHECK(rig.client.latest_frame()->timestamp_ms == before.timestamp_ms);
  CHECK(rig.client.latest_frame()->texels == before.texels);
}

TEST_CASE("a stray reply is counted and not taken for the awaited one", "[dsacon][client]") {
  Rig rig;
  SensorInfo stray;
  stray.nb_matrices = 1;
  const auto stray_bytes = encode_sensor_info(stray);
  rig.hand.before_reply[command_byte(Command::controller_info)] = rig.hand.packet(0x02, stray_bytes);
  REQUIRE(rig.streaming(5.0));
  CHECK(rig.client.counters().unexpected_packets == 1);
  CHECK(rig.client.sensor_info().nb_matrices == 6);
}

TEST_CASE("what arrives while flushing is thrown away, for flush_s", "[dsacon][client]") {
  ClientConfig config;
  config.flush_s = 0.5;
  Rig rig(config);
  // A stale controller info reply, as another process's request might have left.
  ControllerInfo stale;
  stale.serial_no = 1;
  const auto stale_bytes = encode_controller_info(stale);
  rig.hand.after_reply[command_byte(Command::configure_acquisition)] =
      concat({hex("00"), rig.hand.packet(0x01, stale_bytes)});
  REQUIRE(rig.streaming(5.0));
  CHECK(rig.client.controller_info().serial_no == kSerial);
  CHECK(rig.client.counters().unexpected_packets == 0);
  const auto& requests = rig.hand.requests;
  CHECK(requests[1].time_s - requests[0].time_s == Approx(0.5).margin(0.025));
}

namespace {
// A channel that takes at most three bytes per send, as a congested transport might.
class Trickle final : public ByteChannel {
 public:
  explicit Trickle(ByteChannel& inner) : inner_(inner) {}
  std::size_t receive(std::span<std::uint8_t> out) override { return inner_.receive(out); }
  std::size_t send(std::span<const std::uint8_t> bytes) override {
    return inner_.send(bytes.first(std::min<std::size_t>(3, bytes.size())));
  }
  void service() override {}
  bool connected() const override { return true; }

 private:
  ByteChannel& inner_;
};
}  // namespace

TEST_CASE("requests go out whole through a channel that takes a few bytes per tick", "[dsacon][client]") {
  Rig rig;
  Trickle trickle(rig.pipe.host());
  while (rig.now_s < 5.0 && rig.client.state() != ClientState::streaming) {
    rig.hand.tick(rig.now_s);
    rig.client.poll(rig.now_s, trickle);
    rig.now_s += kTick_s;
  }
  CHECK(rig.client.state() == ClientState::streaming);
  CHECK(rig.client.counters().retries == 0);
  CHECK(commands_of(rig.hand.requests) == std::vector<std::uint8_t>{3, 1, 2, 11, 11, 11, 11, 11, 11, 3});
}
