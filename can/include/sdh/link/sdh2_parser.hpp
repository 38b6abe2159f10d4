// SPDX-License-Identifier: Apache-2.0
#pragma once
// The host's side of the SDH2 link: the hand's replies, from bytes in any chunking to typed
// values. Binary responses, ASCII `NAME=values` lines and `E<n>` errors share the stream; `@`
// lines are the firmware's debug output. Bad input of each kind is counted and skipped, and the
// next good reply still parses (see sdh2_framer.hpp for how the stream is resynchronised). On
// RS-232 every binary response ends in a CRC16: one that does not match is never believed; it is
// counted (crc_errors, and the checksums in frames) and dropped, and the request it answered
// times out and is sent again, as Schunk's library retries after its CRC error.
// No allocation, no exceptions.

#include "sdh/link/sdh2_commands.hpp"
#include "sdh/link/sdh2_framer.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace sdh::sdh2 {

/// How much of an ASCII reply's text is kept: a version, a date, nine temperatures.
constexpr std::size_t kMaxReplyTextBytes = 96;

enum class ReplyKind : std::uint8_t {
  binary,  ///< a binary response
  ascii,   ///< `NAME=values`, `NAME(axis)=value` or `NAME`
  error,   ///< `E<n>`: the firmware refused the last command
};

struct Reply {
  ReplyKind kind = ReplyKind::ascii;
  /// binary: cmd_code; ascii: the echoed name. Not meaningful for an error.
  Command command = Command::ver;
  /// binary: status_code; error: n of E<n> (never ok); ascii: ok.
  ReturnCode status = ReturnCode::ok;
  /// ascii `NAME(axis)=…`: the axis; otherwise kAllAxes.
  std::int8_t axis = kAllAxes;
  /// binary: nb_valid_parameters (≤ 7); ascii: the numbers read (0 for a text reply like VER).
  std::uint8_t value_count = 0;
  /// binary: bit i set when values[i] is NaN or infinite. ASCII values are always finite.
  std::uint8_t non_finite_mask = 0;
  /// values[value_count…] are 0.
  std::array<double, kMaxValues> values{};
  /// ascii: the text after '='; error: any text after the number. Cut at kMaxReplyTextBytes.
  std::array<char, kMaxReplyTextBytes> text{};
  std::uint8_t text_length = 0;
  bool text_truncated = false;

  std::string_view text_view() const { return {text.data(), text_length}; }
};

/// Framing counters, then one per way a delivered line or message can be refused.
/// frames.lines = ascii_replies + error_replies + debug_lines + empty_lines + malformed_lines +
/// unknown_names + bad_number_lines, and frames.binary_messages = binary_replies + crc_errors.
struct ReplyCounters {
  FrameCounters frames;
  std::uint64_t binary_replies = 0;
  std::uint64_t ascii_replies = 0;
  std::uint64_t error_replies = 0;
  std::uint64_t non_finite_replies = 0;  ///< binary replies delivered with non_finite_mask set
  std::uint64_t crc_errors = 0;          ///< binary replies whose CRC16 did not match: dropped
  std::uint64_t debug_lines = 0;         ///< `@…`, skipped
  std::uint64_t empty_lines = 0;         ///< blank lines, skipped
  std::uint64_t malformed_lines = 0;     ///< not NAME[(axis)][=values] in upper case, or a bad E<n>
  std::uint64_t unknown_names = 0;       ///< well formed, but no such command
  std::uint64_t bad_number_lines = 0;    ///< a numeric reply with a non-number or over 9 values
};

class ReplyParser {
 public:
  /// `crc`: whether the link's binary responses end in a CRC16 (RS-232) or not (CAN, TCP).
  explicit ReplyParser(BinaryCrc crc = BinaryCrc::none) : framer_(Direction::to_host, crc) {}

  /// Takes as many of `bytes` as fit (at most free_space()); returns how many.
  std::size_t feed(std::span<const std::uint8_t> bytes) { return framer_.feed(bytes); }
  std::size_t free_space() const { return framer_.free_space(); }
  std::size_t pending_bytes() const { return framer_.pending_bytes(); }

  /// The next reply the bytes fed so far complete; false when there is none yet.
  bool next(Reply& reply);

  /// Drops every byte fed and not yet returned (after a timeout: what is left is a lost tail).
  void discard_pending() { framer_.discard_pending(); }

  ReplyCounters counters() const;

 private:
  bool read_line(std::string_view line, Reply& reply);
  bool read_binary(const Frame& frame, Reply& reply);

  Framer framer_;
  ReplyCounters counters_;  // all but `frames`, which the framer keeps
};

}  // namespace sdh::sdh2
