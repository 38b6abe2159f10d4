# SPDX-License-Identifier: Apache-2.0
# The main job's session driver, summary and figures (tools/demo) on a short real session over
# TCP (no guest, beside other tests), and the paper's examples on the whole stack on vcan.
# Included from tests/CMakeLists.txt.
add_test(NAME "demo: session summary and figures on tcp"
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/demo-session tcp ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR}/vcan-sim/scenarios/wood_block.toml)
set_tests_properties("demo: session summary and figures on tcp" PROPERTIES TIMEOUT 180)
# check-examples on made-up recordings: each assertion it makes, broken alone, fails it.
add_test(NAME "demo: check-examples fails each assertion it makes"
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/test_check_examples.py)
# The paper's Examples 1–7 on each shipped object on vcan, with Δφ chosen so that each limit is
# a score of steps away (see examples-1-7).
foreach(object_and_step IN ITEMS wood_cylinder:1.5 plastic_cylinder:1.0 plastic_ellipse:0.75
                                 cardboard_box:0.25 wood_block:0.25 wood_prism:0.25)
  string(REPLACE ":" ";" object_and_step "${object_and_step}")
  list(GET object_and_step 0 object)
  list(GET object_and_step 1 step_deg)
  sdh_add_vcan_test(NAME "demo: examples 1–7, ${object}, on vcan"
                    COMMAND ${CMAKE_CURRENT_LIST_DIR}/examples-1-7 can ${CMAKE_BINARY_DIR}
                            ${CMAKE_SOURCE_DIR}/vcan-sim/scenarios/${object}.toml ${step_deg} TIMEOUT 240)
  set_tests_properties("vcan: demo: examples 1–7, ${object}, on vcan" PROPERTIES RUN_SERIAL TRUE)
endforeach()
# The paper's Example 8 on vcan: a random 0–1.5 s delay each way between operator and daemon,
# −5° reached by the reported estimate alone.
sdh_add_vcan_test(NAME "demo: example 8, delayed operator, on vcan"
                  COMMAND ${CMAKE_CURRENT_LIST_DIR}/example-8 can ${CMAKE_BINARY_DIR}
                          ${CMAKE_SOURCE_DIR}/vcan-sim/scenarios/plastic_ellipse.toml TIMEOUT 240)
set_tests_properties("vcan: demo: example 8, delayed operator, on vcan" PROPERTIES RUN_SERIAL TRUE)
