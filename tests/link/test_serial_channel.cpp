// SPDX-License-Identifier: Apache-2.0
// The byte channel over RS-232, on pseudo-terminals: the port's settings, transfer both ways,
// a device that goes away and comes back through the same by-id style link, and the paths that
// are refused at start-up or retried.
#include "sdh/link/serial_channel.hpp"

#include "service_until.hpp"

#include "pty_pair.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

using namespace sdh::link;
using sdh::test::point_link;
using sdh::test::PtyPair;
using sdh::test::TempDir;

using sdh::test::service_until;

namespace {

/// Reads what the master has, waiting up to two seconds for `count` bytes.
std::vector<std::uint8_t> read_master(int master, std::size_t count) {
  std::vector<std::uint8_t> out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  std::array<std::uint8_t, 256> chunk{};
  while (out.size() < count && std::chrono::steady_clock::now() < deadline) {
    const ssize_t n = ::read(master, chunk.data(), chunk.size());
    if (n > 0) {
      out.insert(out.end(), chunk.begin(), chunk.begin() + n);
    } else {
      ::usleep(1000);
    }
  }
  return out;
}

std::vector<std::uint8_t> drain(SerialByteChannel& channel) {
  std::vector<std::uint8_t> out;
  std::array<std::uint8_t, 100> chunk{};  // small pieces: boundaries mean nothing
  for (std::size_t n; (n = channel.receive(chunk)) > 0;) out.insert(out.end(), chunk.begin(), chunk.begin() + n);
  return out;
}

void write_master(int master, std::string_view bytes) {
  REQUIRE(::write(master, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size()));
}

const SerialByteChannel::Timing kFastRetry{.first_retry_s = 0.01, .max_retry_s = 0.05, .node_check_s = 0.02};

}  // namespace

TEST_CASE("the port is opened raw, 8N1, without flow control, exclusively, at the baud asked for", "[serial]") {
  PtyPair pty;
  auto opened = SerialByteChannel::open(pty.slave_path(), 115200, kFastRetry);
  INFO(opened.error);
  REQUIRE(opened.channel);
  CHECK(opened.channel->connected());
  CHECK(opened.channel->counters().opens == 1);

  termios t{};
  REQUIRE(::tcgetattr(pty.slave(), &t) == 0);
  CHECK(::cfgetospeed(&t) == B115200);
  CHECK(::cfgetispeed(&t) == B115200);
  CHECK((t.c_lflag & (ICANON | ECHO | ISIG | IEXTEN)) == 0);
  CHECK((t.c_oflag & OPOST) == 0);
  CHECK((t.c_iflag & (IXON | IXOFF | ICRNL | INLCR | ISTRIP)) == 0);
  CHECK((t.c_cflag & CSIZE) == CS8);
  CHECK((t.c_cflag & (PARENB | CSTOPB | CRTSCTS)) == 0);
  CHECK((t.c_cflag & (CLOCAL | CREAD)) == (CLOCAL | CREAD));
  CHECK(t.c_cc[VMIN] == 0);
  CHECK(t.c_cc[VTIME] == 0);
  int exclusive = 0;
  REQUIRE(::ioctl(pty.slave(), TIOCGEXCL, &exclusive) == 0);
  CHECK(exclusive == 1);

  PtyPair slow;
  auto at_9600 = SerialByteChannel::open(slow.slave_path(), 9600, kFastRetry);
  REQUIRE(at_9600.channel);
  REQUIRE(::tcgetattr(slow.slave(), &t) == 0);
  CHECK(::cfgetospeed(&t) == B9600);
  CHECK(at_9600.channel->baud() == 9600);
}

TEST_CASE("bytes cross both ways unchanged, binary included", "[serial]") {
  PtyPair pty;
  auto opened = SerialByteChannel::open(pty.slave_path(), SerialByteChannel::kDefaultBaud, kFastRetry);
  REQUIRE(opened.channel);
  SerialByteChannel& channel = *opened.channel;

  // XON, XOFF, CR and LF among them: raw mode must pass what a line discipline would eat.
  const std::array<std::uint8_t, 8> request{0xAA, 0xAA, 0xAA, 0x11, 0x13, 0x0D, 0x0A, 0x00};
  CHECK(channel.send(request) == request.size());
  REQUIRE(service_until(channel, [&] { return channel.counters().bytes_sent == request.size(); }));
  CHECK(read_master(pty.master(), request.size()) == std::vector<std::uint8_t>(request.begin(), request.end()));

  const std::string reply("\xAA\xAA\xAA\x01\x11\x13\r\nVER", 11);
  write_master(pty.master(), reply);
  std::vector<std::uint8_t> received;
  REQUIRE(service_until(channel, [&] {
    const std::vector<std::uint8_t> more = drain(channel);
    received.insert(received.end(), more.begin(), more.end());
    return received.size() >= reply.size();
  }));
  CHECK(std::string(received.begin(), received.end()) == reply);
  CHECK(channel.counters().bytes_received == reply.size());
}

TEST_CASE("a large burst arrives whole and in order, a queue's worth per service at most", "[serial]") {
  PtyPair pty;
  auto opened = SerialByteChannel::open(pty.slave_path(), SerialByteChannel::kDefaultBaud, kFastRetry);
  REQUIRE(opened.channel);
  SerialByteChannel& channel = *opened.channel;

  constexpr std::size_t kTotal = 3 * SerialByteChannel::kQueueBytes + 123;
  std::vector<std::uint8_t> sent(kTotal);
  for (std::size_t i = 0; i < kTotal; ++i) sent[i] = static_cast<std::uint8_t>(i * 7 + i / 256);
  std::size_t written = 0;
  std::vector<std::uint8_t> received;
  std::size_t most_per_service = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (received.size() < kTotal && std::chrono::steady_clock::now() < deadline) {
    // The hand writes as fast as the pseudo-terminal takes it: more than a queue's worth waits.
    while (written < kTotal) {
      const ssize_t n = ::write(pty.master(), sent.data() + written, kTotal - written);
      if (n <= 0) break;
      written += static_cast<std::size_t>(n);
    }
    ::usleep(2000);
    channel.service();
    const std::vector<std::uint8_t> more = drain(channel);
    most_per_service = std::max(most_per_service, more.size());
    received.insert(received.end(), more.begin(), more.end());
  }
  CHECK(received == sent);
  CHECK(most_per_service <= SerialByteChannel::kQueueBytes);
  CHECK(most_per_service == SerialByteChannel::kQueueBytes);  // the queue, not the wire, bounded it
  CHECK(channel.counters().receive_overflow_stalls > 0);

  // Sending: the queue takes what fits, the rest is the caller's to offer again.
  const std::vector<std::uint8_t> big(SerialByteChannel::kQueueBytes + 10, 0x5A);
  CHECK(channel.send(big) == SerialByteChannel::kQueueBytes);
  REQUIRE(service_until(channel, [&] { return channel.counters().bytes_sent == SerialByteChannel::kQueueBytes; }));
  CHECK(read_master(pty.master(), SerialByteChannel::kQueueBytes).size() == SerialByteChannel::kQueueBytes);
}

TEST_CASE("an adapter unplugged is noticed and counted, and used again when its link comes back", "[serial]") {
  TempDir dir;
  const std::string link = dir / "usb-SCHUNK_DSACON32m-if00-port0";
  auto first = std::make_unique<PtyPair>();
  point_link(link, first->slave_path());
  auto opened = SerialByteChannel::open(link, SerialByteChannel::kDefaultBaud, kFastRetry);
  REQUIRE(opened.channel);
  SerialByteChannel& channel = *opened.channel;
  write_master(first->master(), "ab");
  REQUIRE(service_until(channel, [&] { return channel.counters().bytes_received == 2; }));

  // Unplugged: the terminal hangs up and its node goes; udev removes the by-id link.
  first->unplug();
  ::unlink(link.c_str());
  REQUIRE(service_until(channel, [&] { return channel.counters().disconnects == 1; }));
  CHECK_FALSE(channel.connected());
  CHECK(channel.counters().last_errno == EIO);
  const std::array<std::uint8_t, 1> byte{0x20};
  CHECK(channel.send(byte) == 0);
  REQUIRE(service_until(channel, [&] { return channel.counters().open_failures >= 2; }));
  CHECK(channel.counters().last_errno == ENOENT);
  CHECK_FALSE(channel.connected());

  // Plugged in again: another terminal, the same link.
  PtyPair second;
  point_link(link, second.slave_path());
  REQUIRE(service_until(channel, [&] { return channel.connected(); }));
  CHECK(channel.counters().opens == 2);
  write_master(second.master(), "cd");
  std::vector<std::uint8_t> received;
  REQUIRE(service_until(channel, [&] {
    const std::vector<std::uint8_t> more = drain(channel);
    received.insert(received.end(), more.begin(), more.end());
    return received.size() >= 2;
  }));
  CHECK(std::string(received.begin(), received.end()) == "cd");
  CHECK(channel.send(byte) == 1);
  REQUIRE(service_until(channel, [&] { return channel.counters().bytes_sent == 1; }));
  CHECK(read_master(second.master(), 1) == std::vector<std::uint8_t>{0x20});
}

TEST_CASE("a link re-pointed at another adapter is followed though the first never hung up", "[serial]") {
  TempDir dir;
  const std::string link = dir / "port";
  PtyPair first, second;
  point_link(link, first.slave_path());
  auto opened = SerialByteChannel::open(link, SerialByteChannel::kDefaultBaud, kFastRetry);
  REQUIRE(opened.channel);
  SerialByteChannel& channel = *opened.channel;
  point_link(link, second.slave_path());
  REQUIRE(service_until(channel, [&] { return channel.counters().disconnects == 1; }));
  CHECK(channel.counters().last_errno == ENODEV);
  REQUIRE(service_until(channel, [&] { return channel.connected(); }));
  write_master(second.master(), "x");
  REQUIRE(service_until(channel, [&] { return channel.counters().bytes_received == 1; }));
}

TEST_CASE("a path that is not a serial port is refused at start-up, by name", "[serial]") {
  TempDir dir;
  const std::string file = dir / "not-a-port";
  std::ofstream(file) << "text\n";
  for (const std::string& path : {std::string("/dev/null"), file}) {
    auto opened = SerialByteChannel::open(path, SerialByteChannel::kDefaultBaud, kFastRetry);
    CHECK_FALSE(opened.channel);
    CHECK(opened.error == "serial " + path + ": not a serial port (Inappropriate ioctl for device)");
  }
}

TEST_CASE("an unsupported baud is refused at start-up, by name", "[serial]") {
  auto opened = SerialByteChannel::open("/dev/ttyUSB0", 115201, kFastRetry);
  CHECK_FALSE(opened.channel);
  CHECK(opened.error ==
        "serial /dev/ttyUSB0: 115201 baud is not supported (9600, 19200, 38400, 57600, 115200, 230400, 460800, "
        "921600)");
}

TEST_CASE("a missing device is not connected and retried with backoff, never waited on", "[serial]") {
  const SerialByteChannel::Timing timing{.first_retry_s = 0.05, .max_retry_s = 0.2, .node_check_s = 1.0};
  auto opened = SerialByteChannel::open("/nonexistent/ttyUSB9", SerialByteChannel::kDefaultBaud, timing);
  INFO(opened.error);
  REQUIRE(opened.channel);
  SerialByteChannel& channel = *opened.channel;
  CHECK_FALSE(channel.connected());
  CHECK(channel.counters().open_failures == 1);  // the attempt at start-up
  CHECK(channel.counters().last_errno == ENOENT);
  // Attempts at 0, 0.05, 0.15, 0.35 and 0.55 s: a handful in 0.6 s of services every millisecond.
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(600);
  while (std::chrono::steady_clock::now() < end) {
    channel.service();
    ::usleep(1000);
  }
  CHECK(channel.counters().open_failures >= 4);
  CHECK(channel.counters().open_failures <= 6);
  CHECK_FALSE(channel.connected());
}
