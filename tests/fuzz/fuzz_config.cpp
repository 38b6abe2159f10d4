// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: arbitrary text as sdh-teleopd's configuration file. The loader must answer
// every text with a configuration or with errors, never crash, hang or throw; every error names
// the file, every place of a key given is in the file, and a configuration it accepts passes the
// checks it promises (the limits the daemon relies on).
#include "config.hpp"

#include "fuzz_invariants.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

using sdh::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string source = "fuzz.toml";
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const sdh::daemon::ConfigResult result = sdh::daemon::parse_config(text, source);
  if (!result.config) {
    require(!result.errors.empty(), "a refused configuration has errors");
    require(!result.error.empty(), "a refused configuration has an error text");
    std::size_t length = 0;
    for (const std::string& e : result.errors) {
      require(e.starts_with(source + ":"), "every error names the file");
      require(result.error.find(e) != std::string::npos, "the error text holds every error");
      length += e.size();
    }
    require(result.error.size() >= length, "the error text holds every error");
    return 0;
  }
  require(result.errors.empty() && result.error.empty(), "an accepted configuration has no errors");
  for (const auto& [key, place] : result.places) {
    require(!key.empty(), "a place has its key");
    require(place.starts_with(source + ":"), "every place is in the file");
  }
  const sdh::daemon::DaemonConfig& c = *result.config;
  require(std::isfinite(c.loop_rate_hz) && c.loop_rate_hz >= 10 && c.loop_rate_hz <= 1000, "loop rate in range");
  require(c.joint_link_timeout_s > 0 && c.joint_link_timeout_s <= 5, "joint link timeout in range");
  require(c.tactile_stale_s > 0 && c.tactile_stale_s <= 5, "tactile staleness in range");
  require(c.max_queued_steps >= 1 && c.max_queued_steps <= 1000, "queue bound in range");
  require(c.socket_max_clients >= 1 && c.socket_max_clients <= 1024, "client slots in range");
  require(c.core.params.max_input_age_s <= c.joint_link_timeout_s, "no reading older than a dead link is used");
  require(c.socket_path.size() < 108, "the socket path fits sun_path");
  for (const double s : c.pad_scale) require(std::isfinite(s) && s > 0, "pad scales positive");
  return 0;
}
