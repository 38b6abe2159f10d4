# SPDX-License-Identifier: Apache-2.0
# The manual pages, plain man(7) roff written by hand, each installed with its program's component
# (`cmake --install BUILD --component ...`, and so into the Debian packages, debian/rules).
# tests/man/man.cmake renders each one and checks it against its program's --help.
include(GNUInstallDirs)
install(FILES sdh-teleopd.8 DESTINATION ${CMAKE_INSTALL_MANDIR}/man8 COMPONENT service)
install(FILES sdh-replay.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT service)
install(FILES sdh-teleopd.toml.5 DESTINATION ${CMAKE_INSTALL_MANDIR}/man5 COMPONENT service)
install(FILES sdh-teleop.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT client)
install(FILES sdh-candump.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT tools)
install(FILES sdh-sim.1 sdh-robustness.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT sim)
