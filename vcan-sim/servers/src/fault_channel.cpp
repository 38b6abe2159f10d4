// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/fault_channel.hpp"

#include <algorithm>
#include <array>

namespace sdh::sim {

FaultChannel::FaultChannel(link::ByteChannel& inner, const FaultConfig& config)
    : inner_(inner), config_(config), random_(config.seed) {}

std::size_t FaultChannel::receive(std::span<std::uint8_t> out) {
  if (now_s_ < incoming_.stalled_until_s) return 0;
  return incoming_.bytes.pop(out);
}

std::size_t FaultChannel::send(std::span<const std::uint8_t> bytes) {
  std::size_t taken = 0;
  // Room for two per byte: any byte may be duplicated.
  while (taken < bytes.size() && outgoing_.bytes.free_space() >= 2) pass(bytes[taken++], outgoing_, config_.outgoing);
  return taken;
}

void FaultChannel::service() {
  std::array<std::uint8_t, 256> chunk{};
  if (now_s_ >= outgoing_.stalled_until_s) {
    while (!outgoing_.bytes.empty()) {
      const std::size_t n = outgoing_.bytes.peek(chunk);
      const std::size_t sent = inner_.send(std::span(chunk).first(n));
      outgoing_.bytes.drop(sent);
      if (sent < n) break;
    }
  }
  inner_.service();
  while (incoming_.bytes.free_space() >= 2 * chunk.size()) {
    const std::size_t n = inner_.receive(chunk);
    if (n == 0) break;
    for (std::size_t i = 0; i < n; ++i) pass(chunk[i], incoming_, config_.incoming);
  }
}

void FaultChannel::pass(std::uint8_t byte, Stage& stage, const FaultRates& rates) {
  if (config_.silence.contains(now_s_)) {
    ++counters_.silenced;
    return;
  }
  if (!rates_active_) {
    stage.bytes.push(std::span(&byte, 1));
    return;
  }
  if (random_.chance(rates.drop)) {
    ++counters_.dropped;
    return;
  }
  if (random_.chance(rates.corrupt)) {
    byte = static_cast<std::uint8_t>(byte ^ (1 + random_.next() % 255));
    ++counters_.corrupted;
  }
  if (random_.chance(rates.delay)) {
    stage.stalled_until_s = std::max(stage.stalled_until_s, now_s_ + rates.delay_s);
    ++counters_.delays;
  }
  stage.bytes.push(std::span(&byte, 1));
  if (random_.chance(rates.duplicate)) {
    stage.bytes.push(std::span(&byte, 1));
    ++counters_.duplicated;
  }
}

}  // namespace sdh::sim
