# SPDX-License-Identifier: Apache-2.0
# The hand links: byte channels over SocketCAN, RS-232 and TCP, and the SDH2 and DSACON32m codecs.
add_library(sdh_link INTERFACE)
target_include_directories(sdh_link INTERFACE include)

# Transports for a real-time loop: every call non-blocking, no allocation after open. Beside them,
# for start-up only, what the kernel says about a CAN interface (its bitrate) over rtnetlink.
add_library(sdh_transport STATIC src/can_socket.cpp src/can_byte_channel.cpp src/serial_channel.cpp
  src/tcp_channel.cpp src/can_link_info.cpp src/can_link_query.cpp)
target_link_libraries(sdh_transport PUBLIC sdh_link)

include(sdh2.cmake)
include(dsacon.cmake)
