# SPDX-License-Identifier: Apache-2.0
# Installs sdh-teleopd as a system service: its units, its user and runtime directory, the hand's
# CAN interface for systemd-networkd, and the default configuration in /etc/sdh-teleop (the path
# ExecStart= passes). Units, sysusers.d and tmpfiles.d snippets, the .network file and the journal
# catalog go under PREFIX/lib, where systemd looks for both /usr and /usr/local.
# Component "service": `cmake --install BUILD --component service`; the client, the tools and the
# emulator are the components client, tools and sim.
include(GNUInstallDirs)

# The unit names the daemon's path, which depends on the prefix given at install time
# (`cmake --install --prefix`), so its ExecStart= is written then; the source names /usr/bin,
# the path of a Debian package.
install(CODE "
  file(READ \"${CMAKE_CURRENT_SOURCE_DIR}/sdh-teleopd.service\" unit)
  string(REPLACE \"ExecStart=/usr/bin/sdh-teleopd \"
                 \"ExecStart=\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/sdh-teleopd \" unit \"\${unit}\")
  file(WRITE \"${CMAKE_CURRENT_BINARY_DIR}/for-install/sdh-teleopd.service\" \"\${unit}\")
  file(INSTALL DESTINATION \"\${CMAKE_INSTALL_PREFIX}/lib/systemd/system\" TYPE FILE
       FILES \"${CMAKE_CURRENT_BINARY_DIR}/for-install/sdh-teleopd.service\")
" COMPONENT service)
install(FILES sdh-teleopd.socket DESTINATION lib/systemd/system COMPONENT service)
install(FILES sdh-teleop.sysusers.conf DESTINATION lib/sysusers.d RENAME sdh-teleop.conf COMPONENT service)
install(FILES 80-sdh-teleop-can0.network DESTINATION lib/systemd/network COMPONENT service)
install(FILES sdh-teleop.tmpfiles.conf DESTINATION lib/tmpfiles.d RENAME sdh-teleop.conf COMPONENT service)
# The journal catalog: what each of the daemon's MESSAGE_IDs means (`journalctl -x`). Debian's
# systemd package runs `journalctl --update-catalog` on it by its trigger on that directory;
# elsewhere run it after installing.
install(FILES sdh-teleop.catalog DESTINATION lib/systemd/catalog COMPONENT service)
install(FILES ${PROJECT_SOURCE_DIR}/config/sdh-teleopd.toml DESTINATION /etc/sdh-teleop COMPONENT service)
