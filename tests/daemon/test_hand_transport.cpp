// SPDX-License-Identifier: Apache-2.0
// The daemon's links as the configuration opens them: a serial port by its path, described for
// the journal, and a path that is no port refused at start-up with the link's name.
#include "hand_transport.hpp"

#include "pty_pair.hpp"

#include <catch2/catch.hpp>

using namespace sdh::daemon;

TEST_CASE("a serial link opens its device and says which, at which baud", "[transport]") {
  sdh::test::PtyPair pty;
  LinkConfig config;
  config.transport = Transport::serial;
  config.device = pty.slave_path();
  config.baud = 57600;
  HandTransport::Opened opened = HandTransport::open(config, "tactile link");
  INFO(opened.error);
  REQUIRE(opened.transport);
  CHECK(opened.transport->description() == "serial " + pty.slave_path() + " at 57600 baud");
  CHECK(opened.transport->channel().connected());
  CHECK_FALSE(opened.transport->bus_off());
}

TEST_CASE("a serial link on something that is no port is refused, naming the link", "[transport]") {
  LinkConfig config;
  config.transport = Transport::serial;
  config.device = "/dev/null";
  HandTransport::Opened opened = HandTransport::open(config, "tactile link");
  CHECK_FALSE(opened.transport);
  CHECK(opened.error == "tactile link: serial /dev/null: not a serial port (Inappropriate ioctl for device)");
}
