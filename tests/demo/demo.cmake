# The main job's session driver, summary and figures (tools/demo) on short real sessions: over
# TCP (no guest, beside other tests) and on vcan. Included from tests/CMakeLists.txt.
add_test(NAME "demo: session summary and figures on tcp"
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/demo-session tcp ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR}/vcan-sim/scenarios/wood_block.toml)
set_tests_properties("demo: session summary and figures on tcp" PROPERTIES TIMEOUT 180)
sdh_add_vcan_test(NAME "demo: session summary and figures on vcan"
                  COMMAND ${CMAKE_CURRENT_LIST_DIR}/demo-session can ${CMAKE_BINARY_DIR}
                          ${CMAKE_SOURCE_DIR}/vcan-sim/scenarios/cardboard_box.toml TIMEOUT 240)
set_tests_properties("vcan: demo: session summary and figures on vcan" PROPERTIES RUN_SERIAL TRUE)
# The paper's Example 8 on vcan: a random 0–1.5 s delay each way between operator and daemon,
# −5° reached by the reported estimate alone.
sdh_add_vcan_test(NAME "demo: example 8, delayed operator, on vcan"
                  COMMAND ${CMAKE_CURRENT_LIST_DIR}/example-8 can ${CMAKE_BINARY_DIR}
                          ${CMAKE_SOURCE_DIR}/vcan-sim/scenarios/plastic_ellipse.toml TIMEOUT 240)
set_tests_properties("vcan: demo: example 8, delayed operator, on vcan" PROPERTIES RUN_SERIAL TRUE)
