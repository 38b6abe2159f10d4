# SPDX-License-Identifier: Apache-2.0
# A quasi-static plant, a scripted operator and texel synthesis, shared by the core's tests, the
# scenario tool and the benchmarks. A test fixture, not the emulator (that is vcan-sim/).
add_library(sdh_test_support STATIC quasi_static_plant.cpp scenario.cpp texel_synthesis.cpp)
target_include_directories(sdh_test_support PUBLIC .)
target_link_libraries(sdh_test_support PUBLIC sdh_core)

# The daemon's control tick against the emulator in one process on one simulated clock; shared by
# the lockstep tests and the robustness figures.
add_library(sdh_lockstep STATIC lockstep/lockstep_rig.cpp)
target_include_directories(sdh_lockstep PUBLIC lockstep)
target_link_libraries(sdh_lockstep PUBLIC sdh_daemon sdh_sim_plants)
