// SPDX-License-Identifier: Apache-2.0
#pragma once
// The flight recorder's dump file, and its replay through Core::step (README "Flight
// recorder"). Non-real-time code: it allocates and does I/O.
//
// Format, version 1, little-endian, every field at its natural alignment:
//
//   offset  size  field
//   0       8     magic "SDHFLT\r\n"
//   8       4     version (1)
//   12      4     header size in bytes (FileHeader, 96)
//   16      4     sizeof(CoreConfig)     } the layouts of this build; a reader refuses a file
//   20      4     sizeof(Core)           } whose sizes differ from its own (a core changed since:
//   24      4     sizeof(TickRecord)     } re-record), since the sections below are those
//   28      4     sizeof(Inputs)         } structs' bytes as they are in memory
//   32      4     sizeof(Outputs)        }
//   36      4     cause (DumpCause: 1 fault, 2 object_lost, 3 request)
//   40      4     flags: bit 0 a Core section follows the CoreConfig
//   44      4     reserved (0)
//   48      8     record count N
//   56      8     the first record's tick
//   64      8     loop rate, Hz (double)
//   72      8     when it was written: seconds since the Unix epoch (double)
//   80      16    the project's version that wrote it, NUL-padded
//   96            CoreConfig: the core's configuration; Core(config) is the core of a record
//                 flagged kFreshCore
//   …             Core (when flags bit 0): the core's state before the first record's step
//   …             N × TickRecord, oldest first
//
// Without a Core section the first record is one whose core was fresh (kFreshCore). Those structs
// hold only arithmetic values, enums, std::array, std::optional and fixed-size Eigen vectors, so
// their bytes are their value within one build; padding bytes carry nothing and are never
// compared. The file is meant for the build that wrote it, or one whose core has these sizes.

#include "flight_recorder.hpp"

#include "sdh/core.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sdh::daemon {

inline constexpr char kFlightMagic[8] = {'S', 'D', 'H', 'F', 'L', 'T', '\r', '\n'};
inline constexpr std::uint32_t kFlightVersion = 1;

struct FileHeader {
  char magic[8] = {};
  std::uint32_t version = kFlightVersion;
  std::uint32_t header_bytes = sizeof(FileHeader);
  std::uint32_t core_config_bytes = sizeof(CoreConfig);
  std::uint32_t core_bytes = sizeof(Core);
  std::uint32_t record_bytes = sizeof(TickRecord);
  std::uint32_t inputs_bytes = sizeof(Inputs);
  std::uint32_t outputs_bytes = sizeof(Outputs);
  std::uint32_t cause = 0;
  std::uint32_t flags = 0;
  std::uint32_t reserved = 0;
  std::uint64_t record_count = 0;
  std::uint64_t first_tick = 0;
  double loop_rate_hz = 0.0;
  double written_unix_s = 0.0;
  char program_version[16] = {};
};
static_assert(sizeof(FileHeader) == 96, "the dump header's layout is documented above");

/// A dump as read back.
struct FlightDump {
  FileHeader header{};
  CoreConfig config{};
  std::optional<Core> core;  ///< the state before records[0]; none: records[0] is fresh
  std::vector<TickRecord> records;
};

/// The ring's records from its replay start, as a dump; false with `error` when the ring has no
/// record to start from or the file cannot be written.
bool write_dump(const std::string& path, const FlightRecorder& ring, const CoreConfig& config, double loop_rate_hz,
                DumpCause cause, double written_unix_s, std::size_t& records, std::string& error);
/// The same from a dump read back (for tests that alter one).
bool write_dump(const std::string& path, const FlightDump& dump, std::string& error);

/// Reads a dump; none with `error` saying what is wrong (not a dump, another version or layout,
/// truncated).
std::optional<FlightDump> read_dump(const std::string& path, std::string& error);

/// The first field in which two outputs differ, bit for bit (doubles by their bits: -0 is not 0,
/// and a NaN equals only the same NaN), or nullptr when none does. `recorded`/`replayed` get
/// both values as text.
const char* first_difference(const Outputs& a, const Outputs& b, std::string& a_text, std::string& b_text);

struct ReplayResult {
  std::size_t records = 0;  ///< records read
  std::size_t steps = 0;    ///< core steps replayed and compared
  bool identical = true;
  /// The first difference: its record, tick, field and both values.
  std::size_t record = 0;
  std::uint64_t tick = 0;
  std::string field;
  std::string recorded;
  std::string replayed;
};

/// Runs the dump's inputs back through Core::step from its core (or a fresh one) and compares
/// every output with the recorded one; stops at the first difference.
ReplayResult replay(const FlightDump& dump);

}  // namespace sdh::daemon
