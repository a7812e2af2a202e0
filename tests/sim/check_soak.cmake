# A short soak (docs/sim.md, "Soak"): ROOMS generated rooms x the five policies at one speed,
# DURATION s flights. No collision, no non-finite value, no step outside the room, every flight
# lands; the rooms on disk are gen-room's; a flight replayed with scout-sim run gives the same
# cells as in the soak.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${SIM} soak --rooms ${ROOMS} --policies all5 --speeds 0.5 --seed 1
                        --duration ${DURATION} --jobs 2 --no-progress --out ${OUT}/soak
                RESULT_VARIABLE rc OUTPUT_VARIABLE so ERROR_VARIABLE se)
message("${so}${se}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "scout-sim soak failed with status ${rc}")
endif()
file(READ ${OUT}/soak/summary.json j)
math(EXPR want "${ROOMS} * 5")
string(JSON flights GET "${j}" flights)
if(NOT flights EQUAL want)
  message(FATAL_ERROR "summary.json: ${flights} flights, expected ${want}")
endif()
foreach(k collisions non_finite escapes errors failed_flights)
  string(JSON v GET "${j}" ${k})
  if(NOT v EQUAL 0)
    message(FATAL_ERROR "summary.json: ${k} = ${v}, expected 0")
  endif()
endforeach()
string(JSON v GET "${j}" supervisor emergency_flights)
string(JSON nl GET "${j}" supervisor not_landed_flights)
if(NOT v EQUAL 0 OR NOT nl EQUAL 0)
  message(FATAL_ERROR "summary.json: ${v} emergencies, ${nl} flights that did not land")
endif()
execute_process(COMMAND ${SIM} gen-room --seed 2 --out ${OUT}/room_2.json --quiet)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/room_2.json
                        ${OUT}/soak/rooms/room_2.json RESULT_VARIABLE differ)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "soak/rooms/room_2.json differs from gen-room --seed 2")
endif()
file(STRINGS ${OUT}/soak/flights.csv rows)
list(LENGTH rows n)
math(EXPR want "${want} + 1")
if(NOT n EQUAL want)
  message(FATAL_ERROR "flights.csv has ${n} lines, expected ${want}")
endif()
# The last flight (frontier in the last room) replayed on its own.
list(GET rows -1 row)
string(REPLACE "," ";" f "${row}")
list(GET f 0 room)
list(GET f 1 policy)
list(GET f 2 speed)
list(GET f 3 seed)
list(GET f 5 cells)
execute_process(COMMAND ${SIM} run --room ${OUT}/soak/rooms/room_${room}.json --policy ${policy}
                        --speed ${speed} --seed ${seed} --duration ${DURATION} --no-pictures
                        --quiet --out ${OUT}/replay RESULT_VARIABLE rc)
file(READ ${OUT}/replay/summary.json r)
string(JSON v GET "${r}" cells_visited)
if(NOT rc EQUAL 0 OR NOT v EQUAL cells)
  message(FATAL_ERROR "room ${room} ${policy} ${speed} seed ${seed}: soak visited ${cells} cells, "
                      "the replay (status ${rc}) ${v}")
endif()
message("soak of ${flights} flights: no collision, no non-finite value, every flight landed; "
        "the replayed flight visits the same ${cells} cells")
