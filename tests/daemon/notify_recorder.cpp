// SPDX-License-Identifier: Apache-2.0
// systemd's notify socket for shell tests: binds PATH and prints each message it receives as one
// line, "pid=PID READY=1 STATUS=…" (the message's newlines as blanks), until it is killed.
//
//   notify-recorder PATH
#include "notify_listener.hpp"

#include <algorithm>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fputs("usage: notify-recorder PATH\n", stderr);
    return 2;
  }
  sdh::test::NotifyListener listener(argv[1]);
  std::printf("listening %s\n", argv[1]);
  std::fflush(stdout);
  for (;;) {
    const auto message = listener.receive(3600.0);
    if (!message) continue;
    std::string text = message->text;
    std::replace(text.begin(), text.end(), '\n', ' ');
    std::printf("pid=%d %s\n", static_cast<int>(message->pid), text.c_str());
    std::fflush(stdout);
  }
}
