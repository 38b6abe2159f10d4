// SPDX-License-Identifier: Apache-2.0
#pragma once
// Cuts the SDH2's byte stream, where ASCII lines and binary messages share one channel, into
// whole lines and whole binary messages, and throws away everything else, counted.
//
// A byte ≥ 128 where a line would start begins a binary message (no ASCII byte is ≥ 128), and
// its header fixes its length. Anywhere inside a line it means the line was cut short: the line
// is dropped and the binary message read. Lines end at '\n'; '\r' is dropped. A control byte
// other than '\t' cannot be in a line either: it is dropped with the partial line before it, so
// binary debris does not glue itself to the front of the next good line. A header that cannot be
// right loses its first byte and the scan resumes at the next. On a link whose binary messages
// carry a CRC16 (RS-232) the header's lengths count it, and a whole message whose CRC is wrong is
// still delivered, marked and counted, so that the parser above can refuse it (the host throws
// it away, the hand answers crc_error, as Schunk's firmware does). Nothing grows: input waits in
// a fixed queue, a line in a fixed buffer.

#include "sdh/link/byte_queue.hpp"
#include "sdh/link/sdh2_binary.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace sdh::sdh2 {

/// Every byte fed ends up in exactly one of bytes_in_frames, bytes_dropped or pending_bytes().
struct FrameCounters {
  std::uint64_t bytes_fed = 0;           ///< taken by feed()
  std::uint64_t bytes_in_frames = 0;     ///< in delivered lines (with their '\r's and '\n') and binary messages
  std::uint64_t bytes_dropped = 0;       ///< every byte thrown away, for whichever reason below
  std::uint64_t lines = 0;               ///< lines delivered
  std::uint64_t binary_messages = 0;     ///< binary messages delivered
  std::uint64_t garbage_bytes = 0;       ///< control bytes outside any binary message
  std::uint64_t bad_binary_headers = 0;  ///< bytes ≥ 128 whose header could not be right
  std::uint64_t cut_lines = 0;           ///< partial lines dropped at a control byte or a binary message
  std::uint64_t overlong_lines = 0;      ///< lines over kMaxLineBytes, dropped up to their '\n'
  std::uint64_t discarded_partials = 0;  ///< discard_pending() calls that had something to throw away
  /// Binary messages delivered with a CRC16 that does not match (in binary_messages too), and the
  /// last one's checksums: the one it carried and the one its bytes give.
  std::uint64_t bad_crcs = 0;
  std::uint16_t last_bad_crc_carried = 0;
  std::uint16_t last_bad_crc_computed = 0;
};

enum class FrameKind : std::uint8_t { line, binary };

struct Frame {
  FrameKind kind = FrameKind::line;
  /// A line's text without '\r' and '\n', or a whole binary message, its CRC16 included when the
  /// link has one. Valid until the next call into the framer.
  std::span<const std::uint8_t> bytes;
  /// A binary message whose CRC16 does not match: its bytes cannot be believed.
  bool bad_crc = false;
};

class Framer {
 public:
  static constexpr std::size_t kInputCapacity = 1024;
  /// Longest line, '\r's included, '\n' not: replies are far shorter (7 values of "-90.0").
  static constexpr std::size_t kMaxLineBytes = 256;

  /// `crc`: whether the link's binary messages end in a CRC16 (RS-232) or not (CAN, TCP).
  explicit Framer(Direction direction, BinaryCrc crc = BinaryCrc::none) : direction_(direction), crc_(crc) {}
  BinaryCrc binary_crc() const { return crc_; }

  /// Takes as many of `bytes` as there is room for (see free_space()); returns how many.
  std::size_t feed(std::span<const std::uint8_t> bytes);
  std::size_t free_space() const { return input_.free_space(); }
  /// Bytes fed and not yet delivered or dropped: a partial line or message, or unread input.
  std::size_t pending_bytes() const { return input_.size() + line_raw_bytes_; }

  /// The next whole line or binary message, if the bytes fed so far complete one.
  bool next(Frame& frame);

  /// Drops everything pending, e.g. a message cut short that no byte will ever complete (the
  /// stream has no way to tell a lost tail from a slow one; the caller's timeout does).
  void discard_pending();

  const FrameCounters& counters() const { return counters_; }

 private:
  void cut_line();
  void reset_line();

  Direction direction_;
  BinaryCrc crc_;
  link::ByteQueue<kInputCapacity> input_;
  std::array<std::uint8_t, kMaxLineBytes> line_{};
  std::size_t line_length_ = 0;     // bytes stored in line_
  std::size_t line_raw_bytes_ = 0;  // bytes consumed for the current line, '\r's included
  bool skipping_overlong_ = false;  // dropping the rest of an overlong line up to its '\n'
  std::array<std::uint8_t, kMaxBinaryMessageBytes> binary_{};
  FrameCounters counters_;
};

}  // namespace sdh::sdh2
