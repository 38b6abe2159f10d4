# SPDX-License-Identifier: Apache-2.0
# The DSACON32m tactile controller protocol: target sdh_dsacon.
add_library(sdh_dsacon STATIC
  src/dsacon_client.cpp
  src/dsacon_codes.cpp
  src/dsacon_commands.cpp
  src/dsacon_crc.cpp
  src/dsacon_frame.cpp
  src/dsacon_info.cpp
  src/dsacon_packet.cpp
)
target_link_libraries(sdh_dsacon PUBLIC sdh_link sdh_core)
# Used from the real-time loop: no exceptions, like the core.
target_compile_options(sdh_dsacon PRIVATE -fno-exceptions)
