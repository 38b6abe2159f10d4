// SPDX-License-Identifier: Apache-2.0
#include "hand_transport.hpp"

#include <cstdio>

namespace sdh::daemon {

namespace {

std::string can_description(const LinkConfig& config) {
  char ids[48];
  std::snprintf(ids, sizeof ids, " IDs 0x%03X/0x%03X", config.can_ids.host_to_hand, config.can_ids.hand_to_host);
  return config.interface + ids;
}

}  // namespace

HandTransport::Opened HandTransport::open(const LinkConfig& config, const std::string& name) {
  if (config.transport == Transport::can) {
    auto opened = link::CanByteChannel::open(config.interface, config.can_ids, link::StreamEnd::host);
    if (!opened.channel) return {std::nullopt, name + ": " + opened.error};
    return {HandTransport(std::move(*opened.channel), can_description(config)), {}};
  }
  if (config.transport == Transport::serial) {
    auto opened = link::SerialByteChannel::open(config.device, config.baud, link::SerialByteChannel::Timing{});
    if (!opened.channel) return {std::nullopt, name + ": " + opened.error};
    const std::string description = "serial " + config.device + " at " + std::to_string(config.baud) + " baud";
    return {HandTransport(std::move(*opened.channel), description), {}};
  }
  auto opened = link::TcpByteChannel::resolve(config.host, config.port, link::TcpByteChannel::Timing{});
  if (!opened.channel) return {std::nullopt, name + ": " + opened.error};
  return {HandTransport(std::move(*opened.channel), config.host + ":" + std::to_string(config.port)), {}};
}

link::ByteChannel& HandTransport::channel() {
  return std::visit([](auto& c) -> link::ByteChannel& { return c; }, channel_);
}

int HandTransport::last_errno() const {
  if (const auto* tcp = std::get_if<link::TcpByteChannel>(&channel_)) return tcp->counters().last_errno;
  if (const auto* serial = std::get_if<link::SerialByteChannel>(&channel_)) return serial->counters().last_errno;
  return 0;
}

bool HandTransport::bus_off() const {
  const auto* can = std::get_if<link::CanByteChannel>(&channel_);
  return can != nullptr && can->socket().bus_state() == link::BusState::bus_off;
}

}  // namespace sdh::daemon
