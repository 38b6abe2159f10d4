// SPDX-License-Identifier: Apache-2.0
#include "dump_writer.hpp"

#include "flight_file.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <system_error>
#include <vector>

namespace sdh::daemon {

namespace {

constexpr const char* kPrefix = "flight-";
constexpr const char* kSuffix = ".sdhflt";

std::string file_name(double unix_s, DumpCause cause) {
  const auto whole = static_cast<std::time_t>(std::floor(unix_s));
  const int ms = std::clamp(static_cast<int>((unix_s - static_cast<double>(whole)) * 1000.0), 0, 999);
  std::tm utc{};
  gmtime_r(&whole, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%S", &utc);
  char name[96];
  std::snprintf(name, sizeof name, "%s%s.%03dZ-%s%s", kPrefix, stamp, ms, to_string(cause), kSuffix);
  return name;
}

bool is_dump_name(const std::string& name) {
  return name.rfind(kPrefix, 0) == 0 && name.size() > std::char_traits<char>::length(kSuffix) &&
         name.compare(name.size() - std::char_traits<char>::length(kSuffix), std::string::npos, kSuffix) == 0;
}

}  // namespace

DumpWriter::DumpWriter(std::string directory, std::size_t max_files, const CoreConfig& core, double loop_rate_hz)
    : directory_(std::move(directory)), max_files_(max_files), core_(core), loop_rate_hz_(loop_rate_hz) {}

std::optional<DumpResult> DumpWriter::poll(FlightRecorder& ring, double unix_s) {
  if (!ring.frozen()) return std::nullopt;
  DumpResult result;
  result.cause = ring.cause();
  result.request_id = ring.request_id();
  const std::filesystem::path dir(directory_);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  std::string name = file_name(unix_s, result.cause);
  // Two dumps within a millisecond (a fault and a request): the second gets a number.
  for (int n = 2; std::filesystem::exists(dir / name, ec) && n < 100; ++n) {
    name = file_name(unix_s, result.cause);
    name.insert(name.size() - std::char_traits<char>::length(kSuffix), "-" + std::to_string(n));
  }
  const std::filesystem::path path = dir / name;
  const std::filesystem::path partial = dir / ("." + name + ".partial");
  std::string error;
  if (write_dump(partial.string(), ring, core_, loop_rate_hz_, result.cause, unix_s, result.records, error)) {
    std::filesystem::rename(partial, path, ec);
    if (ec) {
      error = path.string() + ": " + ec.message();
    } else {
      result.ok = true;
      result.path = path.string();
      if (result.records > 0) result.seconds = static_cast<double>(result.records) / loop_rate_hz_;
    }
  }
  if (!result.ok) {
    std::filesystem::remove(partial, ec);
    result.error = error;
  }
  ring.release();
  if (result.ok) result.removed = prune(name);
  return result;
}

std::size_t DumpWriter::prune(const std::string& keep) {
  std::error_code ec;
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(directory_, ec)) {
    const std::string name = entry.path().filename().string();
    if (is_dump_name(name)) names.push_back(name);
  }
  // The names begin with the UTC time: their order is the order they were written in.
  std::sort(names.begin(), names.end());
  std::size_t removed = 0;
  for (std::size_t i = 0; i + max_files_ < names.size(); ++i) {
    if (names[i] == keep) continue;
    if (std::filesystem::remove(std::filesystem::path(directory_) / names[i], ec)) ++removed;
  }
  return removed;
}

std::string DumpWriter::reply(const DumpResult& r) {
  if (!r.ok) return "err 11 dump not written: " + r.error + "\n";
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.2f", r.seconds);
  return "ok dump " + r.path + " records=" + std::to_string(r.records) + " seconds=" + seconds + "\n";
}

std::string DumpWriter::journal_line(const DumpResult& r) {
  const std::string why = r.cause == DumpCause::request ? "on request" : std::string("on ") + to_string(r.cause);
  if (!r.ok) return "flight recorder: dump " + why + " not written: " + r.error;
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.2f", r.seconds);
  std::string line = "flight recorder: dump " + why + " written to " + r.path + " (" + std::to_string(r.records) +
                     " ticks, " + seconds + " s; sdh-replay runs it back)";
  if (r.removed > 0) line += "; " + std::to_string(r.removed) + " older removed (recorder.max_files)";
  return line;
}

}  // namespace sdh::daemon
