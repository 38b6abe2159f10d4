# SPDX-License-Identifier: Apache-2.0
# sdh/acceptance.hpp from tests/acceptance.toml, the one place the session judges' thresholds are
# defined (see that file), through the sdh_acceptance target. The file is flat `key = value` lines
# on purpose: CMake reads it with a regular expression, and a key it cannot find stops the
# configure with the key's name. Editing the file configures again.
set(SDH_ACCEPTANCE_FILE ${PROJECT_SOURCE_DIR}/tests/acceptance.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SDH_ACCEPTANCE_FILE})
file(READ ${SDH_ACCEPTANCE_FILE} sdh_acceptance_text)

function(sdh_acceptance_value key pattern out)
  if(NOT sdh_acceptance_text MATCHES "\n${key} = (${pattern})\n")
    message(FATAL_ERROR "${SDH_ACCEPTANCE_FILE}: no line '${key} = ...' matching ${pattern}")
  endif()
  set(${out} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()

sdh_acceptance_value(max_estimate_error_deg "[0-9]+\\.[0-9]+" SDH_ACCEPT_MAX_ESTIMATE_ERROR_DEG)
sdh_acceptance_value(min_limit_deg "[0-9]+\\.[0-9]+" SDH_ACCEPT_MIN_LIMIT_DEG)
sdh_acceptance_value(min_force_in_band "[0-9]+\\.[0-9]+" SDH_ACCEPT_MIN_FORCE_IN_BAND)
sdh_acceptance_value(limit_refusals "\\[(\"[a-z_]+\"(, )?)+\\]" sdh_limit_refusals)
string(REGEX REPLACE "^\\[(.*)\\]$" "\\1" SDH_ACCEPT_LIMIT_REFUSALS "${sdh_limit_refusals}")

configure_file(${CMAKE_CURRENT_LIST_DIR}/acceptance.hpp.in ${PROJECT_BINARY_DIR}/generated/sdh/acceptance.hpp @ONLY)
add_library(sdh_acceptance INTERFACE)
target_include_directories(sdh_acceptance INTERFACE ${PROJECT_BINARY_DIR}/generated)
