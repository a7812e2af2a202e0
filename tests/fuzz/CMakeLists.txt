# libFuzzer targets (preset `fuzz`): built only with SCOUT_FUZZ=ON and clang.
if(SCOUT_FUZZ)
  scout_add_fuzzer(fuzz_link_decoder SOURCES fuzz_link_decoder.c LIBS scout_common
                   CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/link)
  # Processor-in-the-loop messages, and the bare-metal image's dispatch (pil_fw.c has no I/O,
  # so it compiles for the host as it is); seeds from make_pil_msg_corpus.py.
  set(pil_fw_src ${SCOUT_ROOT}/stm32_host/port/baremetal/src)
  scout_add_fuzzer(fuzz_pil_msg SOURCES fuzz_pil_msg.c ${pil_fw_src}/pil_fw.c
                   LIBS explore_pil explore scout_common
                   CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/pil_msg)
  target_include_directories(fuzz_pil_msg PRIVATE ${pil_fw_src})
endif()

# The simulator's parsers of outside bytes (the fuzz preset configures sim_host for their
# dependencies; only these sources are compiled): room files, the LCM messages that the
# STM32 node decodes, and fault files (scout-sim run --faults).
if(SCOUT_FUZZ AND TARGET scout_lcm AND TARGET explore)
  set(sim_src ${SCOUT_ROOT}/sim_host/src)
  find_package(nlohmann_json 3 CONFIG REQUIRED)  # imported targets are per directory
  scout_add_fuzzer(fuzz_room SOURCES fuzz_room.cpp ${sim_src}/room.cpp
                   LIBS nlohmann_json::nlohmann_json CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/room)
  scout_add_fuzzer(fuzz_stm32_node SOURCES fuzz_stm32_node.cpp ${sim_src}/stm32_node.cpp
                   LIBS scout_lcm explore
                   CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/stm32_node)
  scout_add_fuzzer(fuzz_faults SOURCES fuzz_faults.cpp ${sim_src}/faults.cpp
                   LIBS nlohmann_json::nlohmann_json explore
                   CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/faults)
  foreach(f fuzz_room fuzz_stm32_node fuzz_faults)
    target_include_directories(${f} PRIVATE ${SCOUT_ROOT}/sim_host/include)
  endforeach()
endif()
if(SCOUT_FUZZ AND NOT TARGET scout_lcm)
  message(WARNING "fuzz: sim_host is not configured (SCOUT_BUILD_SIM=OFF or a missing "
                  "dependency): no fuzz_room / fuzz_stm32_node / fuzz_faults")
endif()
