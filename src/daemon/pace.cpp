// SPDX-License-Identifier: Apache-2.0
#include "pace.hpp"

#include <cmath>

namespace sdh::daemon {

void PaceTracker::update(const PaceInputs& in) {
  if (in.turn_taken) {
    const std::uint64_t step = pace_.step + 1;
    pace_ = StepPace{};
    pace_.step = step;
    pace_.taken_s = in.now_s;
    generation_ = 0;
  }
  if (pace_.step == 0) return;
  if (std::isnan(pace_.planned_s)) {
    if (in.event == Event::turn_started) {
      pace_.planned_s = in.now_s;
      generation_ = in.targets.set;  // the targets this step handed to the joint link
    } else if (in.event == Event::turn_refused) {
      pace_.refused = true;
      pace_.planned_s = pace_.ready_s = in.now_s;
    }
  }
  if (generation_ == 0) return;
  // A later generation on the line carries this step's targets too: they were replaced by it.
  if (std::isnan(pace_.sent_s) && in.targets.sent >= generation_) pace_.sent_s = in.targets.sent_s;
  if (std::isnan(pace_.answered_s) && in.targets.moved >= generation_) {
    pace_.answered_s = in.targets.moved_s;
    pace_.move_end_s = in.targets.move_end_s;
  }
  if (std::isnan(pace_.frame_s) && !std::isnan(pace_.move_end_s) && in.frame_s >= pace_.move_end_s) {
    pace_.frame_s = in.frame_s;
  }
  if (std::isnan(pace_.ready_s) && in.in_grasp) pace_.ready_s = in.now_s;
}

}  // namespace sdh::daemon
