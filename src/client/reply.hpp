// SPDX-License-Identifier: Apache-2.0
#pragma once
// One line from the daemon, classified: a reply `ok …` or `err CODE message`, a `watch`
// telemetry line (starts with `{`), or something the protocol does not have. Also whether an
// `ok` reply answers the command it is matched with (each `ok` names its command).

#include "request.hpp"

#include <string_view>

namespace sdh::client {

enum class LineKind : unsigned char { ok, err, telemetry, unexpected };

struct DaemonLine {
  LineKind kind = LineKind::unexpected;
  /// ok: the text after "ok "; err: the message after the code; telemetry and unexpected: the
  /// whole line. A view into the classified line.
  std::string_view text;
  int error_code = 0;  ///< err only
};

DaemonLine classify_line(std::string_view line);

/// The name of a stable `err` code ("queue_full" for 5), or "unknown" for a code the README
/// does not list.
const char* error_code_name(int code);

/// Stable error codes the client acts on.
constexpr int kErrQueueFull = 5;
constexpr int kErrRefused = 6;

/// Whether the text of an `ok` reply is the one `request` gets: "close" for close, "cw 3
/// queued=…" for cw 3, "state=…" for status, "{…}" for status --json, and so on.
bool ok_answers(const Request& request, std::string_view ok_text);

}  // namespace sdh::client
