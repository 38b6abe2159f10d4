# The hand emulator: protocol servers (physics follows in physics/).
add_subdirectory(servers)
