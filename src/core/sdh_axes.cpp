// SPDX-License-Identifier: Apache-2.0
#include "sdh/sdh_axes.hpp"

namespace sdh {

OpposedJoints planar_from_axes_deg(const SdhAxesDeg& axes_deg) {
  OpposedJoints joints{};
  for (int i = 0; i < kFingers; ++i) {
    joints[i] = {deg_to_rad(axes_deg[kFingerAxes[i][0]]), deg_to_rad(axes_deg[kFingerAxes[i][1]])};
  }
  return joints;
}

void axes_deg_from_planar(const OpposedJoints& joints, SdhAxesDeg& axes_deg) {
  for (int i = 0; i < kFingers; ++i) {
    axes_deg[kFingerAxes[i][0]] = rad_to_deg(joints[i].proximal_rad);
    axes_deg[kFingerAxes[i][1]] = rad_to_deg(joints[i].distal_rad);
  }
}

}  // namespace sdh
