// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/sdh2_hand_parser.hpp"

#include "sdh/link/sdh2_binary.hpp"
#include "sdh/link/sdh2_text.hpp"

#include <algorithm>
#include <cmath>

namespace sdh::sdh2 {

bool RequestParser::next(ReceivedRequest& request) {
  Frame frame;
  while (framer_.next(frame)) {
    request = ReceivedRequest{};
    if (frame.kind == FrameKind::binary) {
      read_binary(frame, request);
      return true;
    }
    if (read_line({reinterpret_cast<const char*>(frame.bytes.data()), frame.bytes.size()}, request)) return true;
  }
  return false;
}

bool RequestParser::read_line(std::string_view line, ReceivedRequest& request) {
  line = trim_blanks(line);
  if (line.empty()) {
    ++counters_.empty_lines;
    return false;
  }
  ++counters_.ascii_requests;
  request.encoding = Encoding::ascii;

  const std::optional<CommandLine> parts = split_command_line(line, /*upper_case_only=*/false);
  if (!parts) {
    refuse(request, ReturnCode::cmd_format_error);
    return true;
  }
  request.command = command_from_name(parts->name);
  if (!request.command) {
    refuse(request, ReturnCode::cmd_unknown);
    return true;
  }
  if (parts->has_axis) {
    const std::optional<std::uint8_t> axis = parse_axis(parts->axis_text);
    if (!axis) {
      const bool all_digits = !parts->axis_text.empty() && std::all_of(parts->axis_text.begin(), parts->axis_text.end(),
                                                                       [](char c) { return c >= '0' && c <= '9'; });
      refuse(request, all_digits ? ReturnCode::index_out_of_bounds : ReturnCode::cmd_format_error);
      return true;
    }
    request.axis = static_cast<std::int8_t>(*axis);
  }
  if (parts->has_values) {
    const std::optional<std::size_t> count = parse_numbers(parts->values_text, request.values);
    if (!count) {
      refuse(request, ReturnCode::cmd_format_error);
      return true;
    }
    request.value_count = static_cast<std::uint8_t>(*count);
  }
  return true;
}

void RequestParser::read_binary(const Frame& frame, ReceivedRequest& request) {
  // The framer delivers only messages whose header passed check_header, so the fields are in range.
  const std::span<const std::uint8_t> message = frame.bytes;
  ++counters_.binary_requests;
  request.encoding = Encoding::binary;
  request.command = static_cast<Command>(message[0]);
  if (frame.bad_crc) {
    refuse(request, ReturnCode::crc_error);
    return;
  }
  request.value_count = message[2];
  for (std::size_t i = 0; i < request.value_count; ++i) {
    const float value = get_float_le(message.subspan(3 + i * kFloatBytes).first<kFloatBytes>());
    if (!std::isfinite(value)) {
      refuse(request, ReturnCode::invalid_parameter);
      return;
    }
    request.values[i] = value;
  }
}

void RequestParser::refuse(ReceivedRequest& request, ReturnCode error) {
  request.error = error;
  request.value_count = 0;
  request.values = {};
  switch (error) {
    case ReturnCode::cmd_unknown: ++counters_.unknown_commands; break;
    case ReturnCode::invalid_parameter: ++counters_.non_finite_requests; break;
    case ReturnCode::crc_error: ++counters_.crc_errors; break;
    default: ++counters_.malformed_requests; break;
  }
}

RequestCounters RequestParser::counters() const {
  RequestCounters all = counters_;
  all.frames = framer_.counters();
  return all;
}

}  // namespace sdh::sdh2
