// SPDX-License-Identifier: Apache-2.0
#pragma once
// The press log: one CSV row per judged press, with what the core's uncertainty is made of (the
// turn it executed, how near the cone's edge, the slips it saw) beside what it reported and the
// truth's error, so that the uncertainty model can be fitted offline
// (tools/robustness/fit-uncertainty).

#include "episode.hpp"

#include <cstdio>
#include <vector>

namespace sdh::robustness {

/// The header row, naming the columns write_press_log_rows writes.
void write_press_log_header(std::FILE* out);

/// One row per press of `result` while grasped, in the order it made them.
void write_press_log_rows(std::FILE* out, const EpisodePlan& plan, const EpisodeResult& result);

}  // namespace sdh::robustness
