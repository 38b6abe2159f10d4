// SPDX-License-Identifier: Apache-2.0
#pragma once
// A scripted fake DSACON32m on the hand end of a MemoryPipe, and a rig that ticks it with a
// Client: for the client's tests and its allocation test.

#include "sdh/link/dsacon_client.hpp"
#include "sdh/link/memory_channel.hpp"
#include "test_dsacon_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>

namespace dsacon_test {

using namespace sdh::dsacon;
using sdh::link::ByteChannel;
using sdh::link::MemoryPipe;

constexpr double kTick_s = 0.01;
constexpr std::uint32_t kSerial = 0x00C0FFEE;

struct Request {
  double time_s = 0.0;
  Parsed packet;
};

// A DSACON32m as far as the client can tell: answers the bring-up queries, pushes frames while
// acquisition runs, and misbehaves as each test scripts it.
class FakeController {
 public:
  explicit FakeController(ByteChannel& wire) : wire_(wire) {}

  // Scripted behaviour.
  double ready_at_s = 0.0;          ///< requests before this are ignored (booting)
  std::vector<double> escape_at_s;  ///< when to send ESC[5n
  bool pushing = false;             ///< acquisition running
  bool floods = false;              ///< pushes frames whatever it is told
  bool rle = true;
  std::vector<MatrixSize> matrices{{6, 14}, {6, 13}, {6, 14}, {6, 13}, {6, 14}, {6, 13}};
  std::uint16_t nb_matrices = 6;
  std::map<std::uint8_t, int> drop_replies;             ///< command → replies to lose
  std::map<std::uint8_t, int> corrupt_replies;          ///< command → replies sent with a bad CRC
  std::map<std::uint8_t, int> wrong_length_replies;     ///< command → replies sent one byte long
  std::map<std::uint8_t, std::uint16_t> error_replies;  ///< command → error code of every reply
  std::map<std::uint8_t, int> pending_replies;          ///< command → E_CMD_PENDING before the first reply
  double pending_interval_s = 0.8;
  std::map<std::uint8_t, Bytes> before_reply;  ///< command → bytes sent once just before its reply
  std::map<std::uint8_t, Bytes> after_reply;   ///< command → bytes sent once just after its reply

  std::vector<Request> requests;
  std::map<std::uint8_t, ThresholdRequest> thresholds;  ///< matrix → the last set-threshold request
  std::vector<std::uint16_t> last_texels;
  std::uint32_t last_timestamp_ms = 0;
  int frames_sent = 0;

  void tick(double now_s) {
    now_s_ = now_s;
    for (const double at : escape_at_s)
      if (at > last_s_ && at <= now_s) send(hex("1b 5b 35 6e"));
    std::array<std::uint8_t, 256> chunk{};
    while (const std::size_t n = wire_.receive(chunk))
      parser_.feed(std::span(chunk).first(n), [&](const Packet& p) { on_request(p); });
    for (auto it = scheduled_.begin(); it != scheduled_.end();) {
      if (it->first <= now_s) {
        send(it->second);
        it = scheduled_.erase(it);
      } else {
        ++it;
      }
    }
    if ((pushing || floods) && now_s >= next_frame_s_) {
      push_frame(now_s);
      next_frame_s_ = now_s + 1.0 / 30.0;
    }
    last_s_ = now_s;
  }

  std::size_t count(Command command) const {
    return static_cast<std::size_t>(std::count_if(
        requests.begin(), requests.end(), [&](const Request& r) { return r.packet.command == command_byte(command); }));
  }

  std::vector<std::uint16_t> texel_pattern(int frame) const {
    std::size_t total = 0;
    for (std::size_t m = 0; m < nb_matrices && m < matrices.size(); ++m)
      total += std::size_t{matrices[m].cells_x} * matrices[m].cells_y;
    std::vector<std::uint16_t> texels(total);
    for (std::size_t i = 0; i < total; ++i)
      texels[i] = static_cast<std::uint16_t>((i * 7 + static_cast<std::size_t>(frame) * 13) % 4096);
    return texels;
  }

  void send(const Bytes& bytes) { REQUIRE(wire_.send(bytes) == bytes.size()); }

  Bytes packet(std::uint8_t command, std::span<const std::uint8_t> payload) const {
    Bytes out(packet_size(payload.size()));
    REQUIRE(encode_packet(command, payload, out) == out.size());
    return out;
  }

  void push_frame(double now_s) {
    last_texels = texel_pattern(frames_sent);
    last_timestamp_ms = static_cast<std::uint32_t>(now_s * 1000.0);
    Bytes payload(kMaxPayloadBytes);
    payload.resize(
        encode_frame(last_timestamp_ms, last_texels, rle ? FrameEncoding::rle : FrameEncoding::raw, payload));
    send(packet(0x00, payload));
    ++frames_sent;
  }

 private:
  Bytes reply_payload(const Packet& p) {
    switch (static_cast<Command>(p.command)) {
      case Command::configure_acquisition: {
        const auto config = decode_configure_acquisition(p.payload);
        REQUIRE(config);
        pushing = config->acquire && config->rate > 0;
        rle = config->rle;
        const auto ack = encode_acknowledge(0);
        return Bytes(ack.begin(), ack.end());
      }
      case Command::controller_info: {
        ControllerInfo info;
        info.serial_no = kSerial;
        info.sw_version = 288;
        info.status_flags = kStatusOperable;
        const auto bytes = encode_controller_info(info);
        return Bytes(bytes.begin(), bytes.end());
      }
      case Command::sensor_info: {
        SensorInfo info;
        info.nb_matrices = nb_matrices;
        const auto bytes = encode_sensor_info(info);
        return Bytes(bytes.begin(), bytes.end());
      }
      case Command::matrix_info: {
        const auto m = decode_matrix_number(p.payload);
        REQUIRE(m);
        MatrixInfo info;
        info.texel_width_mm = info.texel_height_mm = 3.4f;
        info.cells_x = matrices.at(*m).cells_x;
        info.cells_y = matrices.at(*m).cells_y;
        info.fullscale = 4095.0f;
        const auto bytes = encode_matrix_info(info);
        return Bytes(bytes.begin(), bytes.end());
      }
      case Command::set_threshold: {
        const auto request = decode_set_threshold(p.payload);
        REQUIRE(request);
        thresholds[request->matrix] = *request;
        const auto ack = encode_acknowledge(0);
        return Bytes(ack.begin(), ack.end());
      }
      default: FAIL("the client sent an unexpected command"); return {};
    }
  }

  static bool take(std::map<std::uint8_t, int>& script, std::uint8_t command) {
    const auto it = script.find(command);
    if (it == script.end() || it->second == 0) return false;
    --it->second;
    return true;
  }

  void on_request(const Packet& p) {
    requests.push_back(Request{now_s_, Parsed{p.command, Bytes(p.payload.begin(), p.payload.end())}});
    if (now_s_ < ready_at_s) return;
    Bytes payload = reply_payload(p);
    if (const auto it = error_replies.find(p.command); it != error_replies.end()) {
      const auto ack = encode_acknowledge(it->second);
      payload.assign(ack.begin(), ack.end());
    }
    if (take(drop_replies, p.command)) return;
    if (take(wrong_length_replies, p.command)) payload.push_back(0);
    Bytes reply = packet(p.command, payload);
    if (take(corrupt_replies, p.command)) reply.back() ^= 0xFF;
    double reply_at_s = now_s_;
    if (const auto it = pending_replies.find(p.command); it != pending_replies.end()) {
      const auto pending = encode_acknowledge(error_code_value(ErrorCode::cmd_pending));
      for (int k = 0; k < it->second; ++k) {
        scheduled_.emplace_back(reply_at_s, packet(p.command, pending));
        reply_at_s += pending_interval_s;
      }
      pending_replies.erase(it);
    }
    Bytes framed;
    if (const auto it = before_reply.find(p.command); it != before_reply.end()) {
      framed = it->second;
      before_reply.erase(it);
    }
    // A frame on its way when the request came in arrives before the reply.
    if (pushing || floods) {
      Bytes frame(kMaxPayloadBytes);
      frame.resize(encode_frame(0, texel_pattern(0), FrameEncoding::rle, frame));
      const Bytes framed_frame = packet(0x00, frame);
      framed.insert(framed.begin(), framed_frame.begin(), framed_frame.end());
    }
    framed.insert(framed.end(), reply.begin(), reply.end());
    if (const auto it = after_reply.find(p.command); it != after_reply.end()) {
      framed.insert(framed.end(), it->second.begin(), it->second.end());
      after_reply.erase(it);
    }
    scheduled_.emplace_back(reply_at_s, framed);
  }

  ByteChannel& wire_;
  PacketParser parser_;
  std::vector<std::pair<double, Bytes>> scheduled_;
  double now_s_ = 0.0;
  double last_s_ = -1.0;
  double next_frame_s_ = 0.0;
};

struct Rig {
  MemoryPipe pipe;
  FakeController hand{pipe.hand()};
  Client client;
  double now_s = 0.0;

  explicit Rig(const ClientConfig& config = {}) : client(config) {}

  void tick() {
    hand.tick(now_s);
    client.poll(now_s, pipe.host());
    now_s += kTick_s;
  }
  /// Ticks until `done` or `limit_s`; returns whether `done` came true.
  template <class Done>
  bool run_until(Done&& done, double limit_s) {
    while (now_s < limit_s) {
      tick();
      if (done()) return true;
    }
    return false;
  }
  bool streaming(double limit_s) {
    return run_until([&] { return client.state() == ClientState::streaming; }, limit_s);
  }
  bool failed(double limit_s) {
    return run_until([&] { return client.state() == ClientState::failed; }, limit_s);
  }
};

}  // namespace dsacon_test
