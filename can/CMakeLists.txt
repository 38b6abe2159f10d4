# The hand links: byte channels over SocketCAN and TCP, and the SDH2 and DSACON32m codecs.
add_library(sdh_link INTERFACE)
target_include_directories(sdh_link INTERFACE include)

include(sdh2.cmake)
include(dsacon.cmake)
