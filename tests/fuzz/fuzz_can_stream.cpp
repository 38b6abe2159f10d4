// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: CAN frames of arbitrary lengths and contents reassembled into a stream, and
// the stream cut into frames again, must carry exactly the same bytes.
#include "sdh/link/can_stream.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sdh::link::ByteQueue<1024> received;
  std::vector<std::uint8_t> expected;
  // Each frame: one byte of declared length (any value, as a corrupt frame might claim), then
  // up to 8 data bytes taken from the input.
  for (std::size_t i = 0; i < size;) {
    sdh::link::CanFrame frame;
    frame.length = data[i++];
    for (std::size_t k = 0; k < 8 && i < size; ++k) frame.data[k] = data[i++];
    const std::size_t carried = frame.length <= 8 ? frame.length : 8;
    const std::size_t dropped = sdh::link::append_stream_frame(received, frame);
    if (dropped > carried) std::abort();
    expected.insert(expected.end(), frame.data.begin(), frame.data.begin() + static_cast<long>(carried - dropped));
  }
  if (received.size() != expected.size()) std::abort();

  std::vector<std::uint8_t> resent;
  while (!received.empty()) {
    const sdh::link::CanFrame frame = sdh::link::next_stream_frame(received, 0x02A);
    if (frame.length == 0 || frame.length > 8) std::abort();
    resent.insert(resent.end(), frame.data.begin(), frame.data.begin() + frame.length);
    received.drop(frame.length);
  }
  if (resent != expected) std::abort();
  return 0;
}
