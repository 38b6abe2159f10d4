# SPDX-License-Identifier: Apache-2.0
# The hand emulator's physics and sensors: MuJoCo for the two opposed fingers and the object,
# the SDH2 pose controller, DSACON32m texel synthesis, ground truth. Used in lockstep by tests
# and served over the hand's protocols by vcan-sim/servers/.

# Debian's libmujoco-dev ships no CMake config.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
find_package(tomlplusplus 3 REQUIRED)

add_library(sdh_sim STATIC
  src/mjcf.cpp
  src/pad_frame.cpp
  src/pose_controller.cpp
  src/scenario.cpp
  src/simulator.cpp
  src/tactile_synth.cpp
  src/truth.cpp
)
target_include_directories(sdh_sim PUBLIC include)
target_include_directories(sdh_sim SYSTEM PUBLIC ${MUJOCO_INCLUDE_DIR})
target_link_libraries(sdh_sim PUBLIC sdh_core ${MUJOCO_LIBRARY} PRIVATE tomlplusplus::tomlplusplus)
