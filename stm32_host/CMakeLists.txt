# STM32 exploration library (policies + mission supervisor) and the Crazyflie app port.
# Host and Cortex-M4F only: the GAP8 does not fly the drone.
if(SCOUT_PLATFORM STREQUAL "gap8")
  return()
endif()

scout_add_firmware_library(explore
  SOURCES src/explore.c src/explore_supervisor.c src/explore_guard.c src/explore_edge.c src/explore_tof.c
          src/explore_turn.c src/explore_random.c src/explore_wall.c src/explore_spiral.c
          src/explore_rotate.c src/explore_frontier.c src/explore_config.c
          src/target_map.c src/target_link.c
  PUBLIC_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include
  DEPS scout_common)
if(SCOUT_PLATFORM STREQUAL "stm32")
  # Per-function stack use plus the call graph, read by tools/size/explore_report.py.
  target_compile_options(explore PRIVATE -fcallgraph-info=su)
  # The stack report follows the calls into the shared core too (adds .ci files only).
  target_compile_options(scout_common PRIVATE -fcallgraph-info=su)
endif()

# Processor-in-the-loop messages (simulator <-> bare-metal image), outside the explore budget.
scout_add_firmware_library(explore_pil SOURCES src/pil_msg.c
                           PUBLIC_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include DEPS explore)

add_subdirectory(port/crazyflie)
add_subdirectory(port/baremetal)

if(SCOUT_PLATFORM STREQUAL "stm32")
  # Size (.text <= 12 KB, .data + .bss <= 1 KB) and stack (< 512 B per step) budgets.
  find_program(SCOUT_PYTHON3 python3)
  if(SCOUT_PYTHON3)
    add_test(NAME explore_budget
             COMMAND ${SCOUT_PYTHON3} ${SCOUT_ROOT}/tools/size/explore_report.py ${CMAKE_BINARY_DIR})
    set_tests_properties(explore_budget PROPERTIES LABELS "stm32")
  endif()
endif()
