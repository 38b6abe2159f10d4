# The main job's session driver, summary and figures (tools/demo) on a short real session over
# TCP. Included from tests/CMakeLists.txt.
add_test(NAME "demo: session summary and figures on tcp"
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/demo-session ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR}/vcan-sim/scenarios/wood_block.toml)
set_tests_properties("demo: session summary and figures on tcp" PROPERTIES TIMEOUT 180)
