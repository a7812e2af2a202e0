# Exploration library tests: the same sources run on the host (ASan/UBSan) and on the emulated
# Cortex-M4F, and their logs are compared.
if(NOT TARGET explore)
  return()
endif()
scout_add_unit_test(explore_unit
  SOURCES test_main.c test_policies.c test_supervisor.c test_frontier.c fixture.c
  LIBS explore
  PLATFORMS host stm32
  TIMEOUT 120)
target_include_directories(explore_unit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Millions of steps on the host; fewer on the emulated M4 (same code) to stay near 30 s.
scout_add_unit_test(explore_property
  SOURCES test_property.c
  LIBS explore
  PLATFORMS host stm32
  TIMEOUT 300)
if(SCOUT_PLATFORM STREQUAL "stm32")
  target_compile_definitions(explore_property PRIVATE EXPLORE_PROPERTY_STEPS=1000000u)
endif()

# Target map and link receiver (detections -> floor positions), same log on host and M4.
scout_add_unit_test(explore_target_map
  SOURCES test_target_map.c
  LIBS explore
  PLATFORMS host stm32
  TIMEOUT 60)

if(SCOUT_PLATFORM STREQUAL "host")
  add_library(explore_header_cxx OBJECT header_check.cpp)
  target_link_libraries(explore_header_cxx PRIVATE explore)
endif()

# The Crazyflie app itself, against a fake firmware (host only: it leaves appMain with longjmp).
scout_add_unit_test(explore_port
  SOURCES test_port.c fixture.c
  LIBS explore
  PLATFORMS host
  TIMEOUT 60)
if(TARGET explore_port)
  target_include_directories(explore_port PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                  ${SCOUT_ROOT}/stm32_host/port/crazyflie/fw_api)
endif()

# libFuzzer target (fuzz preset); seeds from make_corpus.py.
scout_add_fuzzer(fuzz_explore_step SOURCES fuzz_explore_step.c LIBS explore
                 CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
# Poses, UART bytes, packets and boxes into the target map; seeds from make_corpus_target_link.py.
scout_add_fuzzer(fuzz_target_link SOURCES fuzz_target_link.c LIBS explore
                 CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus_target_link)

# Regression for the door-frame collision found in the simulator: wall-following and spiral
# through the corridor's four 1 m doors, seeds 1..5 at 0.5 and 1.0 m/s, without a collision.
if(SCOUT_PLATFORM STREQUAL "host" AND TARGET scout-sim)
  add_test(NAME explore_corridor_sim
           COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:scout-sim>
                   -DROOM=${SCOUT_ROOT}/rooms/corridor.json -DPOLICIES=wall,spiral,frontier
                   -DFLIGHTS=30 -DNAME=corridor -DOUT=${CMAKE_CURRENT_BINARY_DIR}/corridor_sim
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_sim.cmake)
  set_tests_properties(explore_corridor_sim PROPERTIES TIMEOUT 300 LABELS "sim;explore")
  # The fifth policy's claim: >= 95 % of the paper room (136 of 143 cells) at 0.5 and 1.0 m/s,
  # no collision.
  add_test(NAME explore_frontier_sim
           COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:scout-sim>
                   -DROOM=${SCOUT_ROOT}/rooms/paper.json -DPOLICIES=frontier -DFLIGHTS=10
                   -DMIN_CELLS=136 -DNAME=frontier -DOUT=${CMAKE_CURRENT_BINARY_DIR}/frontier_sim
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_sim.cmake)
  set_tests_properties(explore_frontier_sim PROPERTIES TIMEOUT 300 LABELS "sim;explore")
endif()
