// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/sdh2_parser.hpp"

#include "sdh/link/sdh2_binary.hpp"
#include "sdh/link/sdh2_text.hpp"

#include <algorithm>
#include <cmath>

namespace sdh::sdh2 {

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

void keep_text(Reply& reply, std::string_view text) {
  const std::size_t kept = std::min(text.size(), reply.text.size());
  std::copy_n(text.data(), kept, reply.text.data());
  reply.text_length = static_cast<std::uint8_t>(kept);
  reply.text_truncated = kept < text.size();
}

// `E<n>` with 1 to 3 digits, optionally followed by a blank or ':' and free text (the library
// reads the number with %d and ignores the rest). Returns false if the line is not one.
bool read_error(std::string_view line, Reply& reply) {
  std::size_t end = 1;
  unsigned number = 0;
  while (end < line.size() && is_digit(line[end]) && end <= 3) number = number * 10 + unsigned(line[end++] - '0');
  if (end < line.size() && is_digit(line[end])) return false;
  std::string_view rest = line.substr(end);
  if (!rest.empty() && rest.front() != ' ' && rest.front() != '\t' && rest.front() != ':') return false;
  // E0 would be "success" reported as an error; above the table the firmware has no such code.
  if (number == 0 || !is_return_code(static_cast<std::uint8_t>(std::min(number, 255u)))) return false;
  if (!rest.empty()) rest.remove_prefix(1);
  reply.kind = ReplyKind::error;
  reply.status = static_cast<ReturnCode>(number);
  keep_text(reply, trim_blanks(rest));
  return true;
}

}  // namespace

bool ReplyParser::next(Reply& reply) {
  Frame frame;
  while (framer_.next(frame)) {
    reply = Reply{};
    const bool delivered =
        frame.kind == FrameKind::binary
            ? read_binary(frame, reply)
            : read_line({reinterpret_cast<const char*>(frame.bytes.data()), frame.bytes.size()}, reply);
    if (delivered) return true;
  }
  return false;
}

bool ReplyParser::read_line(std::string_view line, Reply& reply) {
  line = trim_blanks(line);
  if (line.empty()) {
    ++counters_.empty_lines;
    return false;
  }
  if (line.front() == '@') {
    ++counters_.debug_lines;
    return false;
  }
  if (line.front() == 'E' && line.size() > 1 && is_digit(line[1])) {
    if (!read_error(line, reply)) {
      ++counters_.malformed_lines;
      return false;
    }
    ++counters_.error_replies;
    return true;
  }

  const std::optional<CommandLine> parts = split_command_line(line, /*upper_case_only=*/true);
  std::optional<std::uint8_t> axis;
  if (parts && parts->has_axis) axis = parse_axis(parts->axis_text);
  if (!parts || (parts->has_axis && !axis)) {
    ++counters_.malformed_lines;
    return false;
  }
  const std::optional<Command> command = command_from_name(parts->name);
  if (!command) {
    ++counters_.unknown_names;
    return false;
  }
  reply.kind = ReplyKind::ascii;
  reply.command = *command;
  reply.axis = axis ? static_cast<std::int8_t>(*axis) : kAllAxes;
  if (parts->has_values) {
    const std::optional<std::size_t> count = parse_numbers(parts->values_text, reply.values);
    if (count) {
      reply.value_count = static_cast<std::uint8_t>(*count);
    } else if (has_text_reply(*command)) {
      reply.values = {};  // a version such as 0.0.3.1 may have parsed partly before failing
    } else {
      ++counters_.bad_number_lines;
      return false;
    }
  }
  keep_text(reply, parts->values_text);
  ++counters_.ascii_replies;
  return true;
}

bool ReplyParser::read_binary(const Frame& frame, Reply& reply) {
  if (frame.bad_crc) {
    ++counters_.crc_errors;
    return false;
  }
  // The framer delivers only messages whose header passed check_header, so the fields are in range.
  const std::span<const std::uint8_t> message = frame.bytes;
  reply.kind = ReplyKind::binary;
  reply.command = static_cast<Command>(message[0]);
  reply.value_count = message[2];
  reply.status = static_cast<ReturnCode>(message[3]);
  for (std::size_t i = 0; i < reply.value_count; ++i) {
    const float value = get_float_le(message.subspan(4 + i * kFloatBytes).first<kFloatBytes>());
    reply.values[i] = value;
    if (!std::isfinite(value)) reply.non_finite_mask = static_cast<std::uint8_t>(reply.non_finite_mask | (1u << i));
  }
  ++counters_.binary_replies;
  if (reply.non_finite_mask != 0) ++counters_.non_finite_replies;
  return true;
}

ReplyCounters ReplyParser::counters() const {
  ReplyCounters all = counters_;
  all.frames = framer_.counters();
  return all;
}

}  // namespace sdh::sdh2
