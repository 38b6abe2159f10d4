// SPDX-License-Identifier: Apache-2.0
#pragma once
// The hand's side of the SDH2 link, for the emulator and for tests: the host's requests, from
// bytes in any chunking to typed values. ASCII command lines `name[(axis)][=v,…]` in any case,
// and binary requests. A line the firmware would refuse is still returned, with the code it
// would answer, so the emulator can answer it; framing garbage is counted and skipped as on the
// host side (sdh2_framer.hpp). On RS-232 a binary request whose CRC16 does not match is returned
// refused with crc_error, the firmware's own code for a "Cyclic Redundancy Code error while
// receiving binary input" (sdh_return_codes.h), naming the command its first byte says.
// No allocation, no exceptions.

#include "sdh/link/sdh2_commands.hpp"
#include "sdh/link/sdh2_framer.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace sdh::sdh2 {

struct ReceivedRequest {
  Encoding encoding = Encoding::ascii;
  /// nullopt for an ASCII line that names no command (error cmd_unknown, or cmd_format_error
  /// when it is not even shaped like a command).
  std::optional<Command> command;
  /// ok, or what the firmware answers instead of doing it: cmd_unknown (E13), cmd_format_error
  /// (E14: bad syntax, a non-number, too many values), index_out_of_bounds (E26: axis ≥ 7),
  /// invalid_parameter (E23: a binary value that is NaN or infinite), crc_error (E33: a binary
  /// request on RS-232 whose CRC16 does not match).
  ReturnCode error = ReturnCode::ok;
  /// ASCII `name(axis)`: the axis; otherwise kAllAxes.
  std::int8_t axis = kAllAxes;
  /// 0: a read. binary: nb_valid_parameters; ascii: the values after '='.
  std::uint8_t value_count = 0;
  /// values[value_count…] are 0; with error ≠ ok all are 0.
  std::array<double, kMaxValues> values{};
};

/// frames.lines = ascii_requests + empty_lines; frames.binary_messages = binary_requests;
/// unknown_commands + malformed_requests + non_finite_requests + crc_errors = requests returned
/// with an error.
struct RequestCounters {
  FrameCounters frames;
  std::uint64_t ascii_requests = 0;       ///< every ASCII request returned, refused ones included
  std::uint64_t binary_requests = 0;      ///< every binary request returned, refused ones included
  std::uint64_t empty_lines = 0;          ///< blank lines, e.g. the host's " \r\n" resync: no reply
  std::uint64_t unknown_commands = 0;     ///< error = cmd_unknown
  std::uint64_t malformed_requests = 0;   ///< error = cmd_format_error or index_out_of_bounds
  std::uint64_t non_finite_requests = 0;  ///< error = invalid_parameter
  std::uint64_t crc_errors = 0;           ///< error = crc_error
};

class RequestParser {
 public:
  /// `crc`: whether the link's binary requests end in a CRC16 (RS-232) or not (CAN, TCP).
  explicit RequestParser(BinaryCrc crc = BinaryCrc::none) : framer_(Direction::to_hand, crc) {}

  std::size_t feed(std::span<const std::uint8_t> bytes) { return framer_.feed(bytes); }
  std::size_t free_space() const { return framer_.free_space(); }
  std::size_t pending_bytes() const { return framer_.pending_bytes(); }

  /// The next request the bytes fed so far complete; false when there is none yet.
  bool next(ReceivedRequest& request);

  void discard_pending() { framer_.discard_pending(); }

  RequestCounters counters() const;

 private:
  bool read_line(std::string_view line, ReceivedRequest& request);
  void read_binary(const Frame& frame, ReceivedRequest& request);
  void refuse(ReceivedRequest& request, ReturnCode error);

  Framer framer_;
  RequestCounters counters_;  // all but `frames`, which the framer keeps
};

}  // namespace sdh::sdh2
