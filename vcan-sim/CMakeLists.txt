# SPDX-License-Identifier: Apache-2.0
# The hand emulator: MuJoCo physics and sensors, and the SDH2 and DSACON32m protocol servers.
add_subdirectory(physics)
add_subdirectory(servers)
add_subdirectory(sim)
