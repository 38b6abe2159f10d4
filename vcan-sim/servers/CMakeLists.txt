# SPDX-License-Identifier: Apache-2.0
# The emulated hand's protocol servers: the SDH2 firmware and the DSACON32m, each answering a
# ByteChannel on behalf of a plant the physics implements, plus the TCP listening end, the
# pseudo-terminal end and the fault-injecting decorators. Allocation-free after construction and
# exception-free, so that they can run in a paced real-time loop.
add_library(sdh_sim_servers STATIC
  src/can_error_injector.cpp
  src/can_error_window.cpp
  src/delayed_bytes.cpp
  src/dsacon_server.cpp
  src/fault_channel.cpp
  src/pty_channel.cpp
  src/sdh2_server.cpp
  src/tcp_listen_channel.cpp
)
target_include_directories(sdh_sim_servers PUBLIC include)
target_link_libraries(sdh_sim_servers PUBLIC sdh_sdh2 sdh_dsacon sdh_transport)
target_compile_options(sdh_sim_servers PRIVATE -fno-exceptions)
