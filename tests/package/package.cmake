# SPDX-License-Identifier: Apache-2.0
# The Debian packages (debian/), built by dpkg-buildpackage from this build's programs, installed
# into a scratch root and removed (tests/package/deb-package; about a minute on two cores, most
# of it dh_strip and lintian). Not in sanitizer builds: those programs are not what ships.
# Included from tests/CMakeLists.txt.
if(NOT SDH_SANITIZE)
  add_test(NAME "package: the .debs build, install into a scratch root, verify and purge"
           COMMAND ${CMAKE_CURRENT_LIST_DIR}/deb-package ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties("package: the .debs build, install into a scratch root, verify and purge" PROPERTIES
                       TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS package)
endif()
