// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/sdh2_framer.hpp"

#include "sdh/link/sdh2_crc.hpp"

namespace sdh::sdh2 {

namespace {
constexpr std::uint8_t kFirstBinaryByte = 0x80;
constexpr std::size_t kLongestHeaderBytes = 4;  // a response's: code, data bytes, valid, status

bool can_be_in_line(std::uint8_t byte) { return (byte >= 0x20 && byte < 0x7f) || byte == '\t'; }
}  // namespace

std::size_t Framer::feed(std::span<const std::uint8_t> bytes) {
  const std::size_t taken = input_.push(bytes);
  counters_.bytes_fed += taken;
  return taken;
}

bool Framer::next(Frame& frame) {
  while (!input_.empty()) {
    const std::uint8_t byte = input_[0];

    if (skipping_overlong_) {
      if (byte >= kFirstBinaryByte) {
        skipping_overlong_ = false;  // a binary message ends the overlong line as it would any other
        continue;
      }
      input_.drop(1);
      ++counters_.bytes_dropped;
      if (byte == '\n') skipping_overlong_ = false;
      continue;
    }

    if (byte >= kFirstBinaryByte) {
      if (line_raw_bytes_ > 0) cut_line();
      std::array<std::uint8_t, kLongestHeaderBytes> header{};
      const std::size_t have = input_.peek(header);
      const HeaderCheck check = check_header(direction_, std::span(header).first(have), crc_);
      if (check.verdict == HeaderCheck::Verdict::invalid) {
        input_.drop(1);
        ++counters_.bad_binary_headers;
        ++counters_.bytes_dropped;
        continue;
      }
      if (check.verdict == HeaderCheck::Verdict::need_more || input_.size() < check.length) return false;
      const auto message = std::span(binary_).first(check.length);
      input_.pop(message);
      counters_.bytes_in_frames += check.length;
      ++counters_.binary_messages;
      frame = {FrameKind::binary, message, false};
      if (crc_ == BinaryCrc::crc16 && !crc_matches(message)) {
        frame.bad_crc = true;
        ++counters_.bad_crcs;
        counters_.last_bad_crc_carried = carried_crc(message);
        counters_.last_bad_crc_computed = crc16(message.first(message.size() - kCrcBytes));
      }
      return true;
    }

    input_.drop(1);
    if (byte == '\n') {
      counters_.bytes_in_frames += line_raw_bytes_ + 1;
      ++counters_.lines;
      frame = {FrameKind::line, std::span(line_).first(line_length_), false};
      reset_line();
      return true;
    }
    if (byte != '\r' && !can_be_in_line(byte)) {
      ++counters_.garbage_bytes;
      ++counters_.bytes_dropped;
      if (line_raw_bytes_ > 0) cut_line();
      continue;
    }
    if (line_raw_bytes_ == kMaxLineBytes) {
      ++counters_.overlong_lines;
      counters_.bytes_dropped += line_raw_bytes_ + 1;
      reset_line();
      skipping_overlong_ = true;
      continue;
    }
    ++line_raw_bytes_;
    if (byte != '\r') line_[line_length_++] = byte;
  }
  return false;
}

void Framer::discard_pending() {
  const std::size_t pending = pending_bytes();
  if (pending > 0 || skipping_overlong_) ++counters_.discarded_partials;
  counters_.bytes_dropped += pending;
  input_.clear();
  reset_line();
  skipping_overlong_ = false;
}

void Framer::cut_line() {
  ++counters_.cut_lines;
  counters_.bytes_dropped += line_raw_bytes_;
  reset_line();
}

void Framer::reset_line() {
  line_length_ = 0;
  line_raw_bytes_ = 0;
}

}  // namespace sdh::sdh2
