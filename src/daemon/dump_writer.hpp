// SPDX-License-Identifier: Apache-2.0
#pragma once
// The socket thread's side of the flight recorder: when the real-time thread has frozen the ring
// (flight_recorder.hpp), writes it to recorder.directory as
// `flight-YYYYMMDDTHHMMSS.mmmZ-CAUSE.sdhflt` (UTC; written under a temporary name and renamed,
// so a file with that name is always whole), keeps the newest recorder.max_files of them, and
// hands the ring back. Allocates and does I/O: never on the real-time thread.

#include "flight_recorder.hpp"

#include "sdh/params.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace sdh::daemon {

struct DumpResult {
  bool ok = false;
  DumpCause cause = DumpCause::request;
  std::optional<std::uint64_t> request_id;  ///< the `dump` request to answer, if one asked
  std::string path;                         ///< ok: the file written
  std::size_t records = 0;
  double seconds = 0.0;     ///< the time the records span
  std::size_t removed = 0;  ///< older dumps removed to keep max_files
  std::string error;        ///< not ok: why no file was written
};

class DumpWriter {
 public:
  DumpWriter(std::string directory, std::size_t max_files, const CoreConfig& core, double loop_rate_hz);

  /// When the ring is frozen: writes it, hands it back, and says what happened; none otherwise.
  /// `unix_s`: the wall clock, for the file's name and header.
  std::optional<DumpResult> poll(FlightRecorder& ring, double unix_s);

  /// The socket's reply to a `dump` and the journal's line for a result.
  static std::string reply(const DumpResult& result);
  static std::string journal_line(const DumpResult& result);

 private:
  std::size_t prune(const std::string& keep);

  std::string directory_;
  std::size_t max_files_;
  CoreConfig core_;
  double loop_rate_hz_;
};

}  // namespace sdh::daemon
