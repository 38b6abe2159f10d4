// SPDX-License-Identifier: Apache-2.0
// The CAN transport on the real kernel CAN stack (vcan0), checked with can-utils where the
// bytes on the bus matter. Runs through tests/vcan/run-in-vcan.
#include "sdh/link/can_byte_channel.hpp"
#include "sdh/link/can_socket.hpp"

#include <catch2/catch.hpp>

#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace sdh::link;

namespace {

const char* interface_name() {
  const char* name = std::getenv("SDH_VCAN_INTERFACE");
  return name != nullptr ? name : "vcan0";
}

CanByteChannel open_channel(StreamEnd end, int frames_per_service = CanByteChannel::kDefaultFramesPerService) {
  auto opened = CanByteChannel::open(interface_name(), kSdh2CanIds, end, frames_per_service);
  INFO(opened.error);
  REQUIRE(opened.channel);
  return std::move(*opened.channel);
}

void run(const std::string& command) {
  INFO(command);
  REQUIRE(std::system(command.c_str()) == 0);
}

/// candump -L running in the background on the stream's write ID, its output in a file. It is
/// known to be listening once a probe frame on 0x7FF, sent until it shows up, is in the file.
class Candump {
 public:
  Candump() {
    char name[] = "/tmp/sdh-candump-XXXXXX";
    const int fd = ::mkstemp(name);
    REQUIRE(fd >= 0);
    ::close(fd);
    path_ = name;
    const std::string bus = interface_name();
    run("candump -L " + bus + ",02A:7FF,7FF:7FF >" + path_ + " 2>&1 & echo $! >" + path_ + ".pid");
    for (int i = 0; i < 200 && output().find("7FF#") == std::string::npos; ++i) {
      run("cansend " + bus + " 7FF#00");
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    REQUIRE(output().find("7FF#") != std::string::npos);
  }
  ~Candump() {
    std::system(("kill $(cat " + path_ + ".pid) 2>/dev/null; rm -f " + path_ + " " + path_ + ".pid").c_str());
  }
  /// The 0x02A lines once `count` have arrived (or after five seconds).
  std::vector<std::string> stream_lines(std::size_t count) {
    std::vector<std::string> lines;
    for (int i = 0; i < 100; ++i) {
      lines.clear();
      std::istringstream in(output());
      for (std::string line; std::getline(in, line);) {
        if (line.find(" 02A#") != std::string::npos) lines.push_back(line + "\n");
      }
      if (lines.size() >= count) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return lines;
  }

 private:
  std::string output() const {
    std::ifstream in(path_);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string path_;
};

/// Services `channel` until it has nothing left to send or a second passes.
void flush(CanByteChannel& channel) {
  for (int i = 0; i < 1000 && channel.pending_bytes() > 0; ++i) {
    channel.service();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

/// Everything `channel` receives within `wait_ms`.
std::vector<std::uint8_t> drain(CanByteChannel& channel, int wait_ms = 200) {
  std::vector<std::uint8_t> bytes;
  for (int i = 0; i < wait_ms; ++i) {
    channel.service();
    std::array<std::uint8_t, 64> chunk{};
    for (std::size_t n; (n = channel.receive(chunk)) > 0;) bytes.insert(bytes.end(), chunk.begin(), chunk.begin() + n);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return bytes;
}

/// A raw socket of the test's own, to put arbitrary frames (error frames included) on the bus.
class Injector {
 public:
  Injector() {
    auto opened = CanSocket::open(interface_name(), {});
    REQUIRE(opened.socket);
    socket_.emplace(std::move(*opened.socket));
  }
  void raw(canid_t id, std::initializer_list<std::uint8_t> data) {
    can_frame f{};
    f.can_id = id;
    f.len = static_cast<std::uint8_t>(data.size());
    std::copy(data.begin(), data.end(), f.data);
    REQUIRE(::send(socket_->fd(), &f, sizeof f, 0) == static_cast<ssize_t>(sizeof f));
  }

 private:
  std::optional<CanSocket> socket_;
};

// p = [0, -10, 10, -10, 10, -10, 10] as the SDH2 reference writes it: code 0x85, 29 data
// bytes, 7 valid parameters, then the float32s little-endian.
const std::vector<std::uint8_t> kSetTargets = {0x85, 0x1d, 0x07, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x20, 0xc1,
                                               0x00, 0x00, 0x20, 0x41, 0x00, 0x00, 0x20, 0xc1, 0x00, 0x00, 0x20,
                                               0x41, 0x00, 0x00, 0x20, 0xc1, 0x00, 0x00, 0x20, 0x41};

}  // namespace

TEST_CASE("a 31-byte binary command goes out as 8, 8, 8 and 7-byte frames on 0x02A", "[vcan]") {
  CanByteChannel host = open_channel(StreamEnd::host);
  Candump dump;
  REQUIRE(host.send(kSetTargets) == kSetTargets.size());
  flush(host);
  const std::vector<std::string> lines = dump.stream_lines(4);
  // candump -L prints "(seconds.micros) vcan0 02A#851D070000000000".
  const std::array<std::string, 4> expected{"02A#851D070000000000", "02A#0020C10000204100", "02A#0020C10000204100",
                                            "02A#0020C100002041"};
  REQUIRE(lines.size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    INFO(lines[i]);
    CHECK(lines[i].find(" " + std::string(interface_name()) + " " + expected[i] + "\n") != std::string::npos);
  }
  CHECK(host.counters().bytes_sent == 31);
  CHECK(host.socket().counters().frames_sent == 4);
}

TEST_CASE("replies from cansend frames of any size are concatenated in order", "[vcan]") {
  CanByteChannel host = open_channel(StreamEnd::host);
  const std::string bus = interface_name();
  // "VER=0.0.3.1\n" cut into 3 + 8 + 1 bytes, then a binary reply's first 5 bytes.
  run("cansend " + bus + " 02B#564552 && cansend " + bus + " 02B#3D302E302E332E31 && cansend " + bus +
      " 02B#0A && cansend " + bus + " 02B#8401000000");
  const std::vector<std::uint8_t> bytes = drain(host);
  const std::vector<std::uint8_t> expected = {'V', 'E', 'R',  '=',  '0',  '.',  '0',  '.', '3',
                                              '.', '1', '\n', 0x84, 0x01, 0x00, 0x00, 0x00};
  CHECK(bytes == expected);
}

TEST_CASE("only the stream's own ID reaches it", "[vcan]") {
  CanByteChannel host = open_channel(StreamEnd::host);
  const std::string bus = interface_name();
  run("cansend " + bus + " 123#11 && cansend " + bus + " 02A#22 && cansend " + bus + " 02C#33 && cansend " + bus +
      " 0000002B#44 && cansend " + bus + " 02B#R && cansend " + bus + " 02B#55");
  // The extended 0x0000002B and the remote frame share the number, not the stream.
  CHECK(drain(host) == std::vector<std::uint8_t>{0x55});
  CHECK(host.socket().counters().malformed_frames == 0);  // the kernel filter kept them out
}

TEST_CASE("host and hand ends talk across the bus, both ways", "[vcan]") {
  CanByteChannel host = open_channel(StreamEnd::host);
  CanByteChannel hand = open_channel(StreamEnd::hand);
  std::vector<std::uint8_t> sent(1000);
  for (std::size_t i = 0; i < sent.size(); ++i) sent[i] = static_cast<std::uint8_t>(i * 7);
  REQUIRE(host.send(sent) == sent.size());
  std::vector<std::uint8_t> got;
  for (int i = 0; i < 2000 && got.size() < sent.size(); ++i) {
    host.service();
    const std::vector<std::uint8_t> more = drain(hand, 1);
    got.insert(got.end(), more.begin(), more.end());
  }
  CHECK(got == sent);
  // 1000 bytes go out as 125 full frames: the stream fills every frame it can.
  CHECK(host.socket().counters().frames_sent == 125);
  const std::array<std::uint8_t, 4> reply{0x85, 0x1d, 0x07, 0x00};
  hand.send(reply);
  flush(hand);
  CHECK(drain(host) == std::vector<std::uint8_t>(reply.begin(), reply.end()));
}

TEST_CASE("error frames on the bus drive the bus state", "[vcan]") {
  CanByteChannel host = open_channel(StreamEnd::host);
  Injector bus;
  const auto state_after = [&](canid_t id, std::uint8_t crtl) {
    bus.raw(CAN_ERR_FLAG | id, {0, crtl, 0, 0, 0, 0, 0, 0});
    drain(host, 50);
    return host.socket().bus_state();
  };
  CHECK(host.socket().bus_state() == BusState::error_active);
  CHECK(state_after(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING) == BusState::error_warning);
  CHECK(state_after(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE) == BusState::error_passive);
  CHECK(host.connected());
  CHECK(state_after(CAN_ERR_BUSOFF, 0) == BusState::bus_off);
  CHECK_FALSE(host.connected());
  CHECK(state_after(CAN_ERR_RESTARTED, 0) == BusState::error_active);
  CHECK(host.connected());
  const CanCounters& c = host.socket().counters();
  CHECK(c.error_frames == 4);
  CHECK(c.bus_off_events == 1);
  CHECK(c.restarts == 1);
  CHECK(c.frames_received == 0);  // error frames are not data
}

TEST_CASE("frames the kernel had to drop are counted", "[vcan]") {
  auto opened = CanSocket::open(interface_name(), std::array<std::uint32_t, 1>{0x02B});
  REQUIRE(opened.socket);
  CanSocket& slow = *opened.socket;
  const int small = 1;  // the kernel rounds this up to its minimum
  REQUIRE(::setsockopt(slow.fd(), SOL_SOCKET, SO_RCVBUF, &small, sizeof small) == 0);
  CanByteChannel hand = open_channel(StreamEnd::hand, 64);
  std::vector<std::uint8_t> flood(8 * 400, 0xAB);
  for (std::size_t sent = 0; sent < flood.size();) {
    sent += hand.send(std::span(flood).subspan(sent));
    flush(hand);
  }
  std::array<CanFrame, 64> frames;
  std::size_t received = 0;
  for (std::size_t n; (n = slow.receive(frames)) > 0;) received += n;
  CHECK(received < 400);
  // The kernel reports its running drop count with each frame it does deliver: one more frame
  // now carries the count of all that were lost.
  const std::array<std::uint8_t, 1> one{0x01};
  hand.send(one);
  flush(hand);
  REQUIRE(slow.receive(frames) == 1);
  CHECK(slow.counters().kernel_drops == 400 - received);
}

TEST_CASE("send pressure is counted and retried, never waited on, and nothing is lost", "[vcan]") {
  // vcan sends synchronously and never pushes back; a rate-limiting queue in front of it does,
  // with ENOBUFS, as a busy real bus would. (Needs root: it is, inside the test guest.)
  const std::string bus = interface_name();
  run("tc qdisc replace dev " + bus + " root tbf rate 100kbit burst 1600 limit 320");
  struct RemoveQdisc {
    std::string bus;
    ~RemoveQdisc() { std::system(("tc qdisc del dev " + bus + " root").c_str()); }
  } remove{bus};

  // All 200 frames may go in the first service: more than the bucket (1600 bytes) and the queue
  // (320) hold at 16 bytes a frame, so the queue refuses some however slowly the guest runs.
  CanByteChannel host = open_channel(StreamEnd::host, 256);
  CanByteChannel hand = open_channel(StreamEnd::hand);
  std::vector<std::uint8_t> sent(1600);
  for (std::size_t i = 0; i < sent.size(); ++i) sent[i] = static_cast<std::uint8_t>(i * 13 + 1);
  REQUIRE(host.send(sent) == sent.size());
  std::vector<std::uint8_t> got;
  for (int i = 0; i < 5000 && got.size() < sent.size(); ++i) {
    host.service();  // returns at once even while the queue refuses frames
    const std::vector<std::uint8_t> more = drain(hand, 1);
    got.insert(got.end(), more.begin(), more.end());
  }
  CHECK(host.socket().counters().send_would_block > 0);
  CHECK(host.socket().counters().send_errors == 0);
  CHECK(host.pending_bytes() == 0);
  CHECK(got == sent);
}

TEST_CASE("a missing interface is reported by name, with the command that makes it", "[vcan]") {
  const auto opened = CanByteChannel::open("vcan9", kSdh2CanIds, StreamEnd::host);
  CHECK_FALSE(opened.channel);
  CHECK(opened.error.find("vcan9") != std::string::npos);
  CHECK(opened.error.find("ip link add dev vcan9 type vcan") != std::string::npos);
}

TEST_CASE("an interface that is down is reported, with the command that brings it up", "[vcan]") {
  const std::string bus = interface_name();
  run("ip link set down dev " + bus);
  const auto opened = CanByteChannel::open(bus, kSdh2CanIds, StreamEnd::host);
  run("ip link set up dev " + bus);
  CHECK_FALSE(opened.channel);
  CHECK(opened.error.find(bus + ": the interface is down") != std::string::npos);
  CHECK(opened.error.find("ip link set up " + bus) != std::string::npos);
}
