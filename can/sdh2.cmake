# SPDX-License-Identifier: Apache-2.0
# The SDH2 joint controller protocol: target sdh_sdh2. Allocation-free after construction and
# exception-free, for the daemon's real-time loop and the emulator alike.
add_library(sdh_sdh2 STATIC
  src/sdh2_binary.cpp
  src/sdh2_commands.cpp
  src/sdh2_crc.cpp
  src/sdh2_encode.cpp
  src/sdh2_exchange.cpp
  src/sdh2_framer.cpp
  src/sdh2_hand_encode.cpp
  src/sdh2_hand_parser.cpp
  src/sdh2_parser.cpp
  src/sdh2_text.cpp
)
target_link_libraries(sdh_sdh2 PUBLIC sdh_link)
target_compile_options(sdh_sdh2 PRIVATE -fno-exceptions)
