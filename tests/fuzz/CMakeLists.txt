# libFuzzer targets (preset `fuzz`): built only with SCOUT_FUZZ=ON and clang.
if(SCOUT_FUZZ)
  scout_add_fuzzer(fuzz_link_decoder SOURCES fuzz_link_decoder.c LIBS scout_common
                   CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/link)
endif()

# The simulator's parsers of outside bytes (the fuzz preset configures sim_host for their
# dependencies; only these sources are compiled): room files, and the LCM messages that the
# STM32 node decodes.
if(SCOUT_FUZZ AND TARGET scout_lcm AND TARGET explore)
  set(sim_src ${SCOUT_ROOT}/sim_host/src)
  find_package(nlohmann_json 3 CONFIG REQUIRED)  # imported targets are per directory
  scout_add_fuzzer(fuzz_room SOURCES fuzz_room.cpp ${sim_src}/room.cpp
                   LIBS nlohmann_json::nlohmann_json CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/room)
  scout_add_fuzzer(fuzz_stm32_node SOURCES fuzz_stm32_node.cpp ${sim_src}/stm32_node.cpp
                   LIBS scout_lcm explore
                   CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/stm32_node)
  foreach(f fuzz_room fuzz_stm32_node)
    target_include_directories(${f} PRIVATE ${SCOUT_ROOT}/sim_host/include)
  endforeach()
endif()
if(SCOUT_FUZZ AND NOT TARGET scout_lcm)
  message(WARNING "fuzz: sim_host is not configured (SCOUT_BUILD_SIM=OFF or a missing "
                  "dependency): no fuzz_room / fuzz_stm32_node")
endif()
