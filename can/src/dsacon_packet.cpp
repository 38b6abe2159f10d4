// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/dsacon_packet.hpp"

#include "sdh/link/dsacon_bytes.hpp"
#include "sdh/link/dsacon_crc.hpp"

#include <algorithm>

namespace sdh::dsacon {

std::size_t encode_packet(std::uint8_t command, std::span<const std::uint8_t> payload, std::span<std::uint8_t> out) {
  const std::size_t size = packet_size(payload.size());
  if (payload.size() > kMaxPayloadBytes || out.size() < size) return 0;
  for (std::size_t i = 0; i < kPreambleBytes; ++i) out[i] = kPreambleByte;
  out[3] = command;
  put_u16(out, 4, static_cast<std::uint16_t>(payload.size()));
  std::copy(payload.begin(), payload.end(), out.begin() + kHeaderBytes);
  if (!payload.empty()) {
    const std::uint16_t crc = crc16(out.subspan(kPreambleBytes, 3 + payload.size()));
    put_u16(out, kHeaderBytes + payload.size(), crc);
  }
  return size;
}

std::size_t PacketParser::push(std::span<const std::uint8_t> bytes) {
  if (begin_ > 0) {
    // Only a partial candidate (or a preamble prefix) remains: move it to the front so that
    // a whole packet fits behind it.
    std::copy(buffer_.begin() + static_cast<std::ptrdiff_t>(begin_),
              buffer_.begin() + static_cast<std::ptrdiff_t>(end_), buffer_.begin());
    end_ -= begin_;
    begin_ = 0;
  }
  const std::size_t taken = std::min(bytes.size(), buffer_.size() - end_);
  std::copy_n(bytes.begin(), taken, buffer_.begin() + static_cast<std::ptrdiff_t>(end_));
  end_ += taken;
  return taken;
}

void PacketParser::drop_garbage(std::size_t bytes) {
  begin_ += bytes;
  counters_.garbage_bytes += bytes;
  garbage_run_bytes_ += bytes;
  while (garbage_run_bytes_ >= kMaxPreambleSearchBytes) {
    ++counters_.preamble_search_failures;
    garbage_run_bytes_ -= kMaxPreambleSearchBytes;
  }
}

std::optional<Packet> PacketParser::next() {
  const std::span<const std::uint8_t> buffer(buffer_);
  for (;;) {
    // The candidate starts at the last three bytes of a run of 0xAA; the run's end is only known
    // once a byte other than 0xAA follows it.
    std::size_t run_bytes = 0;
    std::size_t command_at = begin_;
    while (command_at < end_ && !(run_bytes >= kPreambleBytes && buffer[command_at] != kPreambleByte)) {
      run_bytes = buffer[command_at] == kPreambleByte ? run_bytes + 1 : 0;
      ++command_at;
    }
    if (command_at == end_) {
      // Keep the tail that may still become a preamble.
      drop_garbage(end_ - begin_ - std::min(run_bytes, kPreambleBytes));
      return std::nullopt;
    }
    drop_garbage(command_at - kPreambleBytes - begin_);
    if (end_ - begin_ < kHeaderBytes) return std::nullopt;

    const std::size_t payload_bytes = get_u16(buffer, begin_ + 4);
    if (payload_bytes > kMaxPayloadBytes) {
      ++counters_.bad_lengths;
      drop_garbage(1);
      continue;
    }
    const std::size_t size = packet_size(payload_bytes);
    if (end_ - begin_ < size) return std::nullopt;

    if (payload_bytes > 0) {
      const std::uint16_t expected = crc16(buffer.subspan(begin_ + kPreambleBytes, 3 + payload_bytes));
      if (get_u16(buffer, begin_ + kHeaderBytes + payload_bytes) != expected) {
        ++counters_.crc_errors;
        drop_garbage(1);
        continue;
      }
    }
    const Packet packet{buffer[begin_ + 3], buffer.subspan(begin_ + kHeaderBytes, payload_bytes)};
    begin_ += size;
    garbage_run_bytes_ = 0;
    ++counters_.packets;
    return packet;
  }
}

bool PacketParser::abandon_front() {
  if (begin_ == end_) return false;
  // What next() leaves is an incomplete candidate, or a tail of at most three 0xAA bytes that
  // has not become one.
  if (end_ - begin_ > kPreambleBytes) ++counters_.truncated;
  drop_garbage(1);
  return true;
}

void PacketParser::reset() { drop_garbage(end_ - begin_); }

}  // namespace sdh::dsacon
