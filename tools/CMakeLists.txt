# The README's main job until the daemon and the emulator exist: the core on a scripted session.
add_executable(sdh-core-scenario core_scenario_main.cpp)
target_link_libraries(sdh-core-scenario PRIVATE sdh_core sdh_test_support)

# Reading candump logs; shared by sdh-candump and its tests.
add_library(sdh_candump_log STATIC candump_log.cpp)
target_include_directories(sdh_candump_log PUBLIC .)
target_link_libraries(sdh_candump_log PUBLIC sdh_link)
