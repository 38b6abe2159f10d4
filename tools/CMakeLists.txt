# The README's main job until the daemon and the emulator exist: the core on a scripted session.
add_executable(sdh-core-scenario core_scenario_main.cpp)
target_link_libraries(sdh-core-scenario PRIVATE sdh_core sdh_test_support)
