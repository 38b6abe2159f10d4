# The operator's client sdh-teleop: the protocol logic in a library for the tests.
add_library(sdh_client STATIC
  line_splitter.cpp
  reply.cpp
  reply_matcher.cpp
  request.cpp
)
target_include_directories(sdh_client PUBLIC .)
