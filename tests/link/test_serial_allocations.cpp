// SPDX-License-Identifier: Apache-2.0
// The serial channel never touches the heap once open: counted over a stream both ways, an
// adapter that goes away, the attempts to open it while it is gone, and its return.
#include "allocation_counter.hpp"

#include "sdh/link/serial_channel.hpp"

#include "pty_pair.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <array>
#include <cstdint>
#include <memory>

using namespace sdh::link;
using namespace sdh::test;

namespace {

/// One tick of a hand that echoes: the channel sends and services, the master answers what it got.
std::uint64_t echo_tick(SerialByteChannel& channel, int master) {
  std::array<std::uint8_t, 64> chunk{};
  channel.send(chunk);
  channel.service();
  const ssize_t n = ::read(master, chunk.data(), chunk.size());
  if (n > 0) (void)!::write(master, chunk.data(), static_cast<std::size_t>(n));
  std::uint64_t received = 0;
  while (const std::size_t got = channel.receive(chunk)) received += got;
  return received;
}

}  // namespace

TEST_CASE("a serial stream, an unplug, the retries and the return allocate nothing", "[serial][allocations]") {
  TempDir dir;
  const std::string link = dir / "port";
  auto first = std::make_unique<PtyPair>();
  point_link(link, first->slave_path());
  const SerialByteChannel::Timing timing{.first_retry_s = 0.002, .max_retry_s = 0.01, .node_check_s = 0.005};
  auto opened = SerialByteChannel::open(link, SerialByteChannel::kDefaultBaud, timing);
  REQUIRE(opened.channel);
  SerialByteChannel& channel = *opened.channel;
  std::uint64_t echoed = 0;

  start_counting_allocations();
  for (int tick = 0; tick < 2000; ++tick) echoed += echo_tick(channel, first->master());
  first->unplug();
  ::unlink(link.c_str());
  for (int tick = 0; tick < 200; ++tick) {
    channel.service();
    ::usleep(500);
  }
  const std::size_t counted_up_to_return = stop_counting_allocations();
  const SerialCounters gone = channel.counters();

  auto second = std::make_unique<PtyPair>();  // the test's own set-up allocates; the channel's work does not
  point_link(link, second->slave_path());
  std::uint64_t echoed_after = 0;
  start_counting_allocations();
  for (int tick = 0; tick < 2000; ++tick) {
    echoed_after += echo_tick(channel, second->master());
    ::usleep(100);
  }
  const std::size_t counted_after_return = stop_counting_allocations();

  CHECK(counted_up_to_return == 0);
  CHECK(counted_after_return == 0);
  CHECK(echoed > 10'000);
  CHECK(gone.disconnects == 1);
  CHECK(gone.open_failures > 5);
  CHECK(channel.counters().opens == 2);
  CHECK(echoed_after > 10'000);
}
