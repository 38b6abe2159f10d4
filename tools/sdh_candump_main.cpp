// SPDX-License-Identifier: Apache-2.0
// sdh-candump: what the SDH2's CAN bus says, as protocol messages.
//
//   sdh-candump [options] [FILE]          decode a `candump -L` log (FILE, or stdin)
//   sdh-candump [options] --interface IF  decode live traffic until interrupted
//
// Options: --joint-ids HOST,HAND and --tactile-ids HOST,HAND (hex) when the bus uses other IDs
// than the defaults 02A,02B and 02C,02D.

#include "bus_decoder.hpp"
#include "candump_log.hpp"
#include "sdh/version.hpp"

#include <poll.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

using namespace sdh;
using namespace sdh::tools;

namespace {

volatile std::sig_atomic_t interrupted = 0;

/// The usage, to stdout for --help (status 0), to stderr after what was wrong otherwise (status 2).
int usage(const char* complaint) {
  if (complaint != nullptr) std::fprintf(stderr, "sdh-candump: %s\n", complaint);
  std::fprintf(complaint == nullptr ? stdout : stderr,
               "usage: sdh-candump [--joint-ids HOST,HAND] [--tactile-ids HOST,HAND] [FILE | --interface IF]\n"
               "       sdh-candump --help | --version\n"
               "  FILE               a candump -L log (default: standard input)\n"
               "  --interface IF     decode live traffic on IF until Ctrl-C\n"
               "  --joint-ids        CAN IDs of the SDH2 joint controller stream (default 02A,02B)\n"
               "  --tactile-ids      CAN IDs of the tactile controller stream (default 02C,02D)\n");
  return complaint == nullptr ? 0 : 2;
}

bool parse_ids(const char* text, link::CanStreamIds& ids) {
  char* end = nullptr;
  const unsigned long host = std::strtoul(text, &end, 16);
  if (end == text || *end != ',') return false;
  const char* second = end + 1;
  const unsigned long hand = std::strtoul(second, &end, 16);
  if (end == second || *end != '\0' || host > 0x7FF || hand > 0x7FF || host == hand) return false;
  ids = {static_cast<std::uint32_t>(host), static_cast<std::uint32_t>(hand)};
  return true;
}

void print(const std::vector<DecodedMessage>& messages) {
  for (const DecodedMessage& m : messages) std::printf("%17.6f  %-12s  %s\n", m.time_s, m.stream, m.text.c_str());
  std::fflush(stdout);
}

int decode_log(std::istream& in, const char* name, BusDecoder& decoder) {
  std::string line;
  int line_number = 0, bad_lines = 0;
  std::vector<DecodedMessage> messages;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const LogLine parsed = parse_candump_line(line);
    if (!parsed.ok) {
      ++bad_lines;
      std::fprintf(stderr, "sdh-candump: %s:%d: %s\n", name, line_number, parsed.error.c_str());
      continue;
    }
    messages.clear();
    decoder.add(parsed.logged, messages);
    print(messages);
  }
  std::printf("\n");
  for (const std::string& s : decoder.summary()) std::printf("%s\n", s.c_str());
  std::printf("log lines: %d, not understood: %d\n", line_number, bad_lines);
  return bad_lines == 0 ? 0 : 1;
}

int decode_live(const std::string& interface, link::CanStreamIds joints, link::CanStreamIds tactile,
                BusDecoder& decoder) {
  const std::array<std::uint32_t, 4> ids{joints.host_to_hand, joints.hand_to_host, tactile.host_to_hand,
                                         tactile.hand_to_host};
  auto opened = link::CanSocket::open(interface, ids);
  if (!opened.socket) {
    std::fprintf(stderr, "sdh-candump: %s\n", opened.error.c_str());
    return 1;
  }
  std::signal(SIGINT, [](int) { interrupted = 1; });
  std::signal(SIGTERM, [](int) { interrupted = 1; });
  link::CanSocket& socket = *opened.socket;
  std::array<link::CanFrame, 64> frames;
  std::vector<DecodedMessage> messages;
  link::BusState shown = socket.bus_state();
  while (!interrupted) {
    pollfd p{socket.fd(), POLLIN, 0};
    if (::poll(&p, 1, 200) <= 0) continue;
    const std::size_t n = socket.receive(frames);
    for (std::size_t i = 0; i < n; ++i) {
      messages.clear();
      const LoggedFrame logged{static_cast<double>(frames[i].kernel_receive_realtime_ns) * 1e-9, interface, frames[i]};
      decoder.add(logged, messages);
      print(messages);
    }
    if (socket.bus_state() != shown) {
      shown = socket.bus_state();
      std::printf("%17s  %-12s  bus %s\n", "", "bus", link::to_string(shown));
    }
  }
  std::printf("\n");
  for (const std::string& s : decoder.summary()) std::printf("%s\n", s.c_str());
  const link::CanCounters& c = socket.counters();
  std::printf("frames received: %llu, error frames: %llu, dropped by the kernel: %u\n",
              static_cast<unsigned long long>(c.frames_received), static_cast<unsigned long long>(c.error_frames),
              c.kernel_drops);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  link::CanStreamIds joints = link::kSdh2CanIds, tactile = link::kTactileCanIds;
  std::string interface, file;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") return usage(nullptr);
    if (arg == "--version") {
      std::printf("sdh-candump %s\n", kVersion);
      return 0;
    }
    if ((arg == "--joint-ids" || arg == "--tactile-ids") && i + 1 < argc) {
      if (!parse_ids(argv[++i], arg == "--joint-ids" ? joints : tactile)) {
        return usage((arg + ": '" + argv[i] + "' is not two different 11-bit hex IDs like 02A,02B").c_str());
      }
    } else if ((arg == "--interface" || arg == "-i") && i + 1 < argc) {
      interface = argv[++i];
    } else if (arg == "--joint-ids" || arg == "--tactile-ids" || arg == "--interface" || arg == "-i") {
      return usage((arg + " needs a value").c_str());
    } else if (!arg.empty() && arg[0] != '-' && file.empty()) {
      file = arg;
    } else {
      return usage((arg.size() > 1 && arg[0] == '-' ? "unknown option '" + arg + "'"
                                                   : "unexpected argument '" + arg + "'")
                       .c_str());
    }
  }
  if (!interface.empty() && !file.empty()) return usage("give a FILE or --interface, not both");
  BusDecoder decoder(joints, tactile);
  if (!interface.empty()) return decode_live(interface, joints, tactile, decoder);
  if (file.empty() || file == "-") return decode_log(std::cin, "stdin", decoder);
  std::ifstream in(file);
  if (!in) {
    std::fprintf(stderr, "sdh-candump: %s: %s\n", file.c_str(), std::strerror(errno));
    return 1;
  }
  return decode_log(in, file.c_str(), decoder);
}
