// SPDX-License-Identifier: Apache-2.0
#include "receive_lines.hpp"

#include <array>

namespace sdh::client {

namespace {

constexpr std::size_t kReadBytes = 16 * 1024;
/// 16 reads of 16 KiB: far more than a second of telemetry, yet a bounded time away from keys.
constexpr int kMaxReadsPerCall = 16;

}  // namespace

Received receive_lines(UnixConnection& connection, LineSplitter& splitter,
                       const std::function<void(std::string_view)>& on_line) {
  std::array<char, kReadBytes> buffer;
  Received received;
  for (int i = 0; i < kMaxReadsPerCall; ++i) {
    const UnixConnection::ReadResult r = connection.read_some(buffer.data(), buffer.size());
    if (r.status != UnixConnection::ReadStatus::data) {
      // The first read found nothing: report that; a later one: data did come.
      if (r.status != UnixConnection::ReadStatus::nothing || i == 0) received.status = r.status;
      received.error = r.error;
      return received;
    }
    received.status = UnixConnection::ReadStatus::data;
    received.overlong_lines += splitter.feed(std::string_view(buffer.data(), r.bytes), on_line);
  }
  return received;
}

}  // namespace sdh::client
