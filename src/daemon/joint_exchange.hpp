// SPDX-License-Identifier: Apache-2.0
#pragma once
// How the daemon's joint link talks to the SDH2 on each transport: the CRC, and how long a resync
// drains. The config check of the fault limits takes its timings from here, so that what it
// promises (one lost reply is ridden through) is what the link does.

#include "config.hpp"

#include "sdh/link/sdh2_exchange.hpp"

namespace sdh::daemon {

/// After a resync on RS-232: Schunk's BinarySync drains 0.5 s, at 115200 baud and about 75 cycles
/// a second, where a late reply can still be on its way for a good part of that.
constexpr double kSerialDrain_s = 0.5;
/// After a resync on CAN and TCP: the SDH2 answers a binary request in about 6 ms there (160
/// cycles a second), so a reply not in by the 0.1 s timeout is lost rather than late, and 50 ms
/// (eight such cycles) throws away whatever of it still comes. Schunk's 0.5 s here made two lost
/// replies in a row cost 1.2 s without a reading, past faults.joint_link_timeout_s.
constexpr double kFramedDrain_s = 0.05;

/// The joint link's exchange on `transport`: on RS-232 the binary messages carry a CRC16 both
/// ways; on CAN and TCP none.
inline sdh2::ExchangeConfig joint_exchange_config(Transport transport) {
  sdh2::ExchangeConfig exchange;
  const bool serial = transport == Transport::serial;
  exchange.binary_crc = serial ? sdh2::BinaryCrc::crc16 : sdh2::BinaryCrc::none;
  exchange.drain_s = serial ? kSerialDrain_s : kFramedDrain_s;
  return exchange;
}

/// What one lost binary reply costs the joint link on `transport` before it reads again: the
/// reply's timeout, then the drain after the resync.
inline double joint_recovery_s(Transport transport) {
  const sdh2::ExchangeConfig exchange = joint_exchange_config(transport);
  return exchange.binary_timeout_s + exchange.drain_s;
}

}  // namespace sdh::daemon
