// SPDX-License-Identifier: Apache-2.0
#include "candump_log.hpp"

#include <charconv>

namespace sdh::tools {

namespace {
int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
LogLine failure(std::string why) { return LogLine{false, {}, std::move(why)}; }
}  // namespace

LogLine parse_candump_line(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
  LogLine out;
  if (line.size() < 2 || line.front() != '(') return failure("expected '(timestamp)' at the start");
  const auto close = line.find(')');
  if (close == std::string_view::npos) return failure("no ')' after the timestamp");
  const std::string_view stamp = line.substr(1, close - 1);
  const auto [stamp_end, stamp_error] = std::from_chars(stamp.data(), stamp.data() + stamp.size(), out.logged.time_s);
  if (stamp_error != std::errc{} || stamp_end != stamp.data() + stamp.size()) {
    return failure("timestamp '" + std::string(stamp) + "' is not a number");
  }

  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') return failure("expected ' interface' after the timestamp");
  rest.remove_prefix(1);
  const auto space = rest.find(' ');
  if (space == std::string_view::npos || space == 0) return failure("expected an interface name and a frame");
  out.logged.interface = std::string(rest.substr(0, space));
  const std::string_view frame = rest.substr(space + 1);

  const auto hash = frame.find('#');
  if (hash == std::string_view::npos) return failure("frame '" + std::string(frame) + "' has no '#'");
  const std::string_view id = frame.substr(0, hash);
  if (id.size() != 3 && id.size() != 8) return failure("identifier '" + std::string(id) + "' is not 3 or 8 hex digits");
  std::uint32_t id_value = 0;
  for (const char c : id) {
    const int d = hex_digit(c);
    if (d < 0) return failure("identifier '" + std::string(id) + "' is not hexadecimal");
    id_value = id_value << 4 | static_cast<std::uint32_t>(d);
  }
  out.logged.extended = id.size() == 8;
  if ((!out.logged.extended && id_value > 0x7FF) || id_value > 0x1FFFFFFF) {
    return failure("identifier '" + std::string(id) + "' is out of range");
  }
  out.logged.frame.id = id_value;

  std::string_view data = frame.substr(hash + 1);
  if (!data.empty() && data.front() == '#') return failure("CAN FD frames are not used by the SDH2");
  if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    out.logged.remote = true;
    out.ok = true;
    return out;
  }
  if (data.size() % 2 != 0 || data.size() > 16) {
    return failure("data '" + std::string(data) + "' is not 0 to 8 whole bytes");
  }
  for (std::size_t i = 0; i < data.size(); i += 2) {
    const int hi = hex_digit(data[i]), lo = hex_digit(data[i + 1]);
    if (hi < 0 || lo < 0) return failure("data '" + std::string(data) + "' is not hexadecimal");
    out.logged.frame.data[i / 2] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  out.logged.frame.length = static_cast<std::uint8_t>(data.size() / 2);
  out.ok = true;
  return out;
}

}  // namespace sdh::tools
