# Processor in the loop: the same mission flown by the host-compiled STM32 node and by the
# bare-metal image under qemu-system-arm (--node qemu) must give the same trajectory.csv bytes
# and the same summary.json (wall-clock fields aside). Skipped (SKIP_REGULAR_EXPRESSION "PIL
# SKIPPED") only when this build has no image (IMAGE empty: no arm-none-eabi-gcc at configure).
if(IMAGE STREQUAL "")
  message("PIL SKIPPED: this build has no processor-in-the-loop image (arm-none-eabi-gcc was "
          "not found when it was configured)")
  return()
endif()
set(args run --room ${ROOM} --policy ${POLICY} --speed ${SPEED} --seed ${SEED}
         --duration ${DURATION} --no-pictures --quiet)
if(DEFINED DETECTOR)
  list(APPEND args --detector ${DETECTOR})
endif()
if(DEFINED FAULTS)
  list(APPEND args --faults ${FAULTS})
endif()
foreach(node host qemu)
  set(extra "")
  if(node STREQUAL "qemu")
    set(extra --qemu-image ${IMAGE})
  endif()
  string(TIMESTAMP t0 "%s")
  execute_process(COMMAND ${SIM} ${args} --node ${node} ${extra} --out ${OUT}/${node}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  string(TIMESTAMP t1 "%s")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "scout-sim run --node ${node} failed with status ${rc}:\n${err}")
  endif()
  math(EXPR wall "${t1} - ${t0}")
  message("--node ${node}: ${DURATION} s simulated in about ${wall} s")
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/host/trajectory.csv
                        ${OUT}/qemu/trajectory.csv RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "--node qemu flew another trajectory than --node host: compare "
                      "${OUT}/host/trajectory.csv and ${OUT}/qemu/trajectory.csv")
endif()
# summary.json: everything but the wall-clock fields (wall_time_s, real_time_factor, render_ms).
foreach(node host qemu)
  file(STRINGS ${OUT}/${node}/summary.json lines)
  list(FILTER lines EXCLUDE REGEX "wall_time|real_time|render_ms")
  string(REPLACE ";" "\n" summary_${node} "${lines}")
endforeach()
if(NOT summary_host STREQUAL summary_qemu)
  file(WRITE ${OUT}/summary_host.txt "${summary_host}")
  file(WRITE ${OUT}/summary_qemu.txt "${summary_qemu}")
  message(FATAL_ERROR "summary.json differs between --node host and --node qemu: compare "
                      "${OUT}/summary_host.txt and ${OUT}/summary_qemu.txt")
endif()
file(SIZE ${OUT}/qemu/trajectory.csv size)
string(LENGTH "${summary_qemu}" ssize)
message("--node qemu = --node host: trajectory.csv (${size} bytes) and summary.json "
        "(${ssize} characters compared) identical")
