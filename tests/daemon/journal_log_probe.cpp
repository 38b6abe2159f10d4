// SPDX-License-Identifier: Apache-2.0
// journal_log on its own, for journal-on-journald: logs one entry and exits.
//   journal_log_probe PRIORITY MESSAGE [KEY=VALUE ...]     PRIORITY: error|warning|notice|info|debug
//   journal_log_probe KIND MESSAGE [KEY=VALUE ...]         KIND: a LogEvent's name (fault_latched)
#include "journal_log.hpp"

#include <iostream>
#include <optional>
#include <string_view>
#include <vector>

using namespace sdh::daemon;

int main(int argc, char** argv) {
  const auto usage = [] {
    std::cerr << "usage: journal_log_probe error|warning|notice|info|debug|KIND MESSAGE [KEY=VALUE ...]\n";
    return 64;
  };
  if (argc < 3) return usage();
  const std::string_view name = argv[1];
  LogPriority priority = LogPriority::debug;
  bool known = false;
  for (const LogPriority p :
       {LogPriority::err, LogPriority::warning, LogPriority::notice, LogPriority::info, LogPriority::debug}) {
    if (name == to_string(p)) {
      priority = p;
      known = true;
    }
  }
  const std::optional<LogEvent> kind = log_event_named(name);
  if (!known && !kind) return usage();
  std::vector<LogField> fields;
  for (int i = 3; i < argc; ++i) {
    const std::string_view assignment = argv[i];
    const std::size_t equals = assignment.find('=');
    if (equals == std::string_view::npos) return usage();
    fields.push_back({assignment.substr(0, equals), assignment.substr(equals + 1)});
  }
  if (kind) {
    journal_log(*kind, argv[2], fields);
  } else {
    journal_log(priority, argv[2], fields);
  }
  return 0;
}
