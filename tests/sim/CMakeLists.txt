# Simulator tests (host only): model unit tests with the shared harness, and CLI tests that run
# the built binaries and check their outputs.
if(NOT SCOUT_PLATFORM STREQUAL "host" OR NOT TARGET scout_sim_core)
  return()
endif()

set(rooms ${SCOUT_ROOT}/rooms)
foreach(t room models camera_model camera_render camera_source dataset)
  scout_add_unit_test(sim_${t} SOURCES test_${t}.cpp LIBS scout_sim_core PLATFORMS host TIMEOUT 120)
  target_compile_definitions(sim_${t} PRIVATE SCOUT_ROOMS_DIR="${rooms}")
  set_tests_properties(sim_${t} PROPERTIES LABELS "unit;host;sim")
endforeach()
set_tests_properties(sim_dataset PROPERTIES TIMEOUT 300)  # renders 128 frames (ASan: ~1 min)

# The GAP8 node and its timing model. The node is compared with scout-nn on the committed tiny
# SSD and, where build/venv can import it (tflite, flatbuffers: no TensorFlow), on the 240x320
# models/ssd_050.tflite, imported at build time.
if(TARGET scout_sim_gap8)
  scout_add_unit_test(sim_gap8_timing SOURCES test_gap8_timing.cpp LIBS scout_sim_gap8
                      PLATFORMS host TIMEOUT 60)
  set_tests_properties(sim_gap8_timing PROPERTIES LABELS "unit;host;sim")
  scout_add_unit_test(sim_gap8_node SOURCES test_gap8_node.cpp LIBS scout_sim_gap8
                      PLATFORMS host TIMEOUT 300)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/out)
  target_compile_definitions(sim_gap8_node PRIVATE SCOUT_NN_BIN="$<TARGET_FILE:scout-nn>"
                             SCOUT_MODELS_DIR="${SCOUT_ROOT}/models" SCOUT_ROOMS_DIR="${rooms}"
                             SCOUT_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
  add_dependencies(sim_gap8_node scout-nn)
  set_tests_properties(sim_gap8_node PROPERTIES LABELS "unit;host;sim")
  set(gap8_venv ${SCOUT_ROOT}/build/venv/bin/python)
  if(EXISTS ${gap8_venv})
    execute_process(COMMAND ${gap8_venv} -c "import tflite, flatbuffers, numpy"
                    RESULT_VARIABLE gap8_import_missing OUTPUT_QUIET ERROR_QUIET)
    if(gap8_import_missing EQUAL 0)
      set(ssd050_bin ${CMAKE_CURRENT_BINARY_DIR}/ssd_050.bin)
      add_custom_command(OUTPUT ${ssd050_bin}
                         COMMAND ${gap8_venv} ${SCOUT_ROOT}/tools/nn/import_tflite.py
                                 ${SCOUT_ROOT}/models/ssd_050.tflite -o ${ssd050_bin}
                         DEPENDS ${SCOUT_ROOT}/models/ssd_050.tflite
                                 ${SCOUT_ROOT}/tools/nn/import_tflite.py
                         COMMENT "import_tflite: models/ssd_050.tflite for sim_gap8_node" VERBATIM)
      add_custom_target(sim_gap8_ssd050 DEPENDS ${ssd050_bin})
      add_dependencies(sim_gap8_node sim_gap8_ssd050)
      target_compile_definitions(sim_gap8_node PRIVATE SCOUT_SSD050_BIN="${ssd050_bin}")
    endif()
  endif()
  if(NOT DEFINED ssd050_bin)
    message(STATUS "sim: build/venv cannot import models/ssd_050.tflite: sim_gap8_node runs "
                   "on the tiny SSD only")
  endif()
endif()

if(NOT TARGET scout-sim)
  return()
endif()

scout_add_unit_test(sim_flight SOURCES test_flight.cpp LIBS scout_sim PLATFORMS host TIMEOUT 120)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/out)
target_compile_definitions(sim_flight PRIVATE SCOUT_ROOMS_DIR="${rooms}"
                                              SCOUT_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
set_tests_properties(sim_flight PROPERTIES LABELS "unit;host;sim")

# The Crazyflie flight model (docs/sim.md, "Crazyflie flight model").
scout_add_unit_test(sim_flight_model SOURCES test_flight_model.cpp LIBS scout_sim PLATFORMS host
                    TIMEOUT 600)
target_compile_definitions(sim_flight_model PRIVATE SCOUT_ROOMS_DIR="${rooms}")
set_tests_properties(sim_flight_model PROPERTIES LABELS "unit;host;sim")

# The closed loop: scoring, the oracle detector, detections into the STM32's target map.
scout_add_unit_test(sim_closed_loop SOURCES test_closed_loop.cpp LIBS scout_sim PLATFORMS host
                    TIMEOUT 600)
target_compile_definitions(sim_closed_loop PRIVATE SCOUT_ROOMS_DIR="${rooms}"
                                                   SCOUT_TEST_ROOMS="${CMAKE_CURRENT_SOURCE_DIR}/rooms")
set_tests_properties(sim_closed_loop PROPERTIES LABELS "unit;host;sim")

# The STM32 node's end of the GAP8 link (link_bytes_t over memq -> decoder -> target map).
scout_add_unit_test(sim_stm32_link SOURCES test_stm32_link.cpp LIBS scout_sim PLATFORMS host
                    TIMEOUT 60)
set_tests_properties(sim_stm32_link PROPERTIES LABELS "unit;host;sim")

set(sim $<TARGET_FILE:scout-sim>)
set(node $<TARGET_FILE:scout-stm32-node>)
set(out ${CMAKE_CURRENT_BINARY_DIR}/out)
set(here ${CMAKE_CURRENT_SOURCE_DIR})

# Coverage bands at 0.5 m/s on the paper's room (docs/results.md): the [min, max] of the 5-seed
# sweep (seeds 1..5) widened by 10 points on each side (twice the largest standard deviation seen
# at 0.5 m/s, wall-following's 4.8 points). Seed 1 must land inside, with zero collisions.
set(band_random 0.42 0.69)  # sweep 52..59 %
set(band_wall 0.31 0.63)    # sweep 41..53 %
set(band_spiral 0.50 0.76)  # sweep 60..66 %
set(band_rotate 0.10 0.30)  # sweep 20..20 %
foreach(p random wall spiral rotate)
  list(GET band_${p} 0 lo)
  list(GET band_${p} 1 hi)
  add_test(NAME sim_policy_${p}
           COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DROOM=${rooms}/paper.json -DPOLICY=${p}
                   -DSPEED=0.5 -DSEED=1 -DOUT=${out}/policy_${p} -DCOV_MIN=${lo} -DCOV_MAX=${hi}
                   -P ${here}/check_run.cmake)
  set_tests_properties(sim_policy_${p} PROPERTIES TIMEOUT 300 LABELS "sim")
endforeach()

# Short closed-loop flights through the CLI: the oracle, and the CNN (the 240x320 width-0.5
# detector, imported at build time from models/ssd_050.tflite).
add_test(NAME sim_closed_loop_oracle
         COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DROOM=${rooms}/paper.json -DDETECTOR=oracle
                 -DDURATION=10 -DFRAMES_MIN=8 -DOUT=${out}/closed_oracle
                 -P ${here}/check_closed_loop.cmake)
set_tests_properties(sim_closed_loop_oracle PROPERTIES TIMEOUT 300 LABELS "sim")
# The shipped trained detector in the loop (models/ssd_050.bin, docs/training.md): a bottle
# 1.5 m in front of the start must be found by the GAP8 node and placed by the STM32.
if(EXISTS ${SCOUT_ROOT}/models/ssd_050.bin)
  add_test(NAME sim_closed_loop_cnn_front
           COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DROOM=${here}/rooms/front_object.json
                   -DDETECTOR=cnn -DMODEL=${SCOUT_ROOT}/models/ssd_050.bin -DDURATION=10
                   -DFRAMES_MIN=5 -DOBJECTS_MIN=1 -DOUT=${out}/closed_cnn_front
                   -P ${here}/check_closed_loop.cmake)
  set_tests_properties(sim_closed_loop_cnn_front PROPERTIES TIMEOUT 300 LABELS "sim")
endif()
# The default detector (no --model: models/ssd_100.bin, width 1.0, 'objects' anchors embedded)
# finds the same bottle.
if(EXISTS ${SCOUT_ROOT}/models/ssd_100.bin)
  add_test(NAME sim_closed_loop_cnn_default
           COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DROOM=${here}/rooms/front_object.json
                   -DDETECTOR=cnn -DDURATION=10 -DFRAMES_MIN=5 -DOBJECTS_MIN=1
                   -DOUT=${out}/closed_cnn_default -P ${here}/check_closed_loop.cmake)
  set_tests_properties(sim_closed_loop_cnn_default PROPERTIES TIMEOUT 300 LABELS "sim")
endif()
if(DEFINED ssd050_bin)
  add_test(NAME sim_closed_loop_cnn
           COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DROOM=${rooms}/paper.json -DDETECTOR=cnn
                   -DMODEL=${ssd050_bin} -DDURATION=8 -DFRAMES_MIN=5 -DOUT=${out}/closed_cnn
                   -P ${here}/check_closed_loop.cmake)
  set_tests_properties(sim_closed_loop_cnn PROPERTIES TIMEOUT 600 LABELS "sim")
  add_dependencies(scout-sim sim_gap8_ssd050)
  add_test(NAME sim_replay
           COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DROOM=${rooms}/paper.json -DMODEL=${ssd050_bin}
                   -DOUT=${out}/replay -P ${here}/check_replay.cmake)
  set_tests_properties(sim_replay PROPERTIES TIMEOUT 300 LABELS "sim")
endif()

add_test(NAME sim_determinism
         COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DROOM=${rooms}/paper.json -DOUT=${out}/determinism
                 -P ${here}/determinism.cmake)
set_tests_properties(sim_determinism PROPERTIES TIMEOUT 300 LABELS "sim")

add_test(NAME sim_sweep
         COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DROOM=${rooms}/paper.json -DOUT=${out}/sweep
                 -P ${here}/check_sweep.cmake)
set_tests_properties(sim_sweep PROPERTIES TIMEOUT 300 LABELS "sim")

# Generated rooms (docs/rooms.md, "Generated rooms").
scout_add_unit_test(sim_room_gen SOURCES test_room_gen.cpp LIBS scout_sim_core PLATFORMS host
                    TIMEOUT 300)
set_tests_properties(sim_room_gen PROPERTIES LABELS "unit;host;sim")
add_test(NAME sim_genroom_cli
         COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DOUT=${out}/genroom -P ${here}/check_genroom.cmake)
set_tests_properties(sim_genroom_cli PROPERTIES TIMEOUT 60 LABELS "sim")
# The soak (docs/sim.md, "Soak"): its per-step checks, and 10 rooms x 5 policies x 60 s.
scout_add_unit_test(sim_soak SOURCES test_soak.cpp LIBS scout_sim PLATFORMS host TIMEOUT 60)
set_tests_properties(sim_soak PROPERTIES LABELS "unit;host;sim")
add_test(NAME sim_soak_short
         COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DROOMS=10 -DDURATION=60 -DOUT=${out}/soak
                 -P ${here}/check_soak.cmake)
set_tests_properties(sim_soak_short PROPERTIES TIMEOUT 600 LABELS "sim")

# Flights that collided before the firmware kept corners that leave a sensor cone off its path
# (explore_edge.h; docs/sim.md, "Soak"): generated rooms of the 250-room soaks (seed 1000) with
# both drone models, and the corridor with the Crazyflie model, each flown a few seconds past its
# old collision. Each of them collides with the firmware before explore_edge, the last two with
# its first version (before contradicting bounds braked).
set(edge_flights "1160:wall:0.5:1000:78:first-order,1127:frontier:1.0:1000:175:first-order,\
1175:frontier:1.0:1000:25:first-order,1185:frontier:0.5:1000:127:first-order,\
1208:frontier:1.0:1000:40:first-order,1220:frontier:0.5:1000:178:first-order,\
1044:frontier:0.5:1000:64:crazyflie,1216:spiral:1.0:1000:157:crazyflie,\
0:wall:0.5:5:95:crazyflie,1063:wall:1.0:1000:159:crazyflie,1174:frontier:1.0:1000:133:crazyflie")
add_test(NAME sim_edge_flights
         COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DROOM=${rooms}/corridor.json
                 "-DFLIGHTS=${edge_flights}" -DOUT=${out}/edge_flights
                 -P ${here}/check_flights.cmake)
set_tests_properties(sim_edge_flights PROPERTIES TIMEOUT 300 LABELS "sim")

# Loopback multicast for the udpm tests: a fixture that fails (with instructions) when it
# cannot be set up, so that the udpm tests never pass without having run over udpm.
add_test(NAME sim_multicast_setup COMMAND bash ${here}/multicast_setup.sh)
set_tests_properties(sim_multicast_setup PROPERTIES TIMEOUT 30 LABELS "sim" FIXTURES_SETUP multicast)
add_test(NAME sim_udpm_smoke
         COMMAND bash ${here}/udpm_smoke.sh ${sim} ${node} ${rooms}/paper.json ${out}/udpm)
set_tests_properties(sim_udpm_smoke PROPERTIES TIMEOUT 300 LABELS "sim" RUN_SERIAL TRUE
                                               FIXTURES_REQUIRED multicast)

# Bad input: a clear message naming the problem, a non-zero exit status, no crash.
function(sim_expect_fail name rc regex)
  add_test(NAME sim_fail_${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=${ARGN}" -DRC=${rc} "-DREGEX=${regex}"
                   -P ${here}/expect_fail.cmake)
  set_tests_properties(sim_fail_${name} PROPERTIES TIMEOUT 60 LABELS "sim")
endfunction()
sim_expect_fail(room_radius 3 "bad room file: .*bad_radius.json:obstacles\\[0\\]\\.circle\\.radius: must be > 0 \\(got -0.3\\)"
                ${sim} run --room ${here}/rooms/bad_radius.json --out ${out}/fail)
sim_expect_fail(room_json 3 "bad room file: .*bad_json.json: invalid JSON"
                ${sim} run --room ${here}/rooms/bad_json.json --out ${out}/fail)
sim_expect_fail(room_open 3 "open_walls.json:walls: no closed polyline"
                ${sim} check-room ${here}/rooms/open_walls.json)
sim_expect_fail(room_missing 3 "no-such.json: cannot open room file"
                ${sim} sweep --room ${here}/rooms/no-such.json --out ${out}/fail)
sim_expect_fail(arg_speed 2 "--speed: \"fast\" is not a number.*usage:"
                ${sim} run --speed fast --room ${rooms}/paper.json)
sim_expect_fail(arg_speed_range 2 "--speed: 7 is out of range"
                ${sim} run --speed 7 --room ${rooms}/paper.json)
sim_expect_fail(arg_policy 2 "unknown policy \"zigzag\""
                ${sim} run --policy zigzag --room ${rooms}/paper.json)
sim_expect_fail(arg_option 2 "unknown option --fast.*usage:" ${sim} run --fast)
sim_expect_fail(arg_missing_value 2 "--seed needs a value" ${sim} run --seed)
sim_expect_fail(arg_command 2 "unknown command \"fly\".*usage:" ${sim} fly)
sim_expect_fail(arg_none 2 "missing command.*usage:" ${sim})
sim_expect_fail(arg_speeds 2 "--speeds: \"x\" is not a speed" ${sim} sweep --speeds 0.5,x)
sim_expect_fail(arg_drone 2 "--drone: \"quad\" is not first-order or crazyflie"
                ${sim} run --drone quad --room ${rooms}/paper.json)
sim_expect_fail(arg_detector 2 "--detector: \"yolo\" is not none, oracle or cnn"
                ${sim} run --detector yolo --room ${rooms}/paper.json)
sim_expect_fail(arg_cnn_model 2 "--detector cnn needs --model FILE.bin: the default model models/ssd_100.bin was not found"
                ${CMAKE_COMMAND} -E env SCOUT_DEFAULT_MODEL=${out}/no-such-default.bin
                ${sim} run --detector cnn --room ${rooms}/paper.json)
sim_expect_fail(arg_frames_none 2 "--frames and --video need --detector oracle or cnn"
                ${sim} run --frames ${out}/fail_frames --room ${rooms}/paper.json)
sim_expect_fail(cnn_model_size 1 "camera"
                ${sim} run --detector cnn --model ${SCOUT_ROOT}/models/ssd_tiny.bin
                --room ${rooms}/paper.json --duration 2 --out ${out}/fail)
sim_expect_fail(cnn_model_missing 1 "no-such.bin: cannot open the model file"
                ${sim} run --detector cnn --model ${out}/no-such.bin --room ${rooms}/paper.json
                --duration 2 --out ${out}/fail)
sim_expect_fail(replay_args 2 "replay needs --frames DIR and --model FILE.bin"
                ${sim} replay --frames ${here}/rooms)
sim_expect_fail(replay_empty 1 "rooms: no .pgm or .png images in the frame folder"
                ${sim} replay --frames ${here}/rooms --model ${SCOUT_ROOT}/models/ssd_tiny.bin
                --out ${out}/fail)
sim_expect_fail(oracle_params 1 "bad_oracle.json: bias must be a finite number"
                ${sim} run --detector oracle --oracle ${here}/rooms/bad_oracle.json
                --room ${rooms}/paper.json --duration 2 --out ${out}/fail)
sim_expect_fail(genroom_seed 2 "gen-room needs --seed N.*usage:" ${sim} gen-room --out ${out}/x.json)
sim_expect_fail(soak_speeds 2 "--speeds: \"x\" is not a speed" ${sim} soak --speeds 0.5,x)
sim_expect_fail(soak_policies 2 "unknown policy \"zigzag\"" ${sim} soak --policies zigzag)
sim_expect_fail(soak_seed 2 "--seed: the seeds of the rooms and runs pass"
                ${sim} soak --rooms 3 --seed 4294967295)
sim_expect_fail(arg_lcm 2 "--lcm: \"tcp\" is not memq, udpm" ${sim} run --lcm tcp)
# The camera commands (docs/sim.md, "Camera"): outputs, determinism, bad input.
file(MAKE_DIRECTORY ${out}/frame)
add_test(NAME sim_frame_cli
         COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DROOM=${rooms}/paper.json -DOUT=${out}/frame
                 -P ${here}/check_frame.cmake)
set_tests_properties(sim_frame_cli PROPERTIES TIMEOUT 120 LABELS "sim")
sim_expect_fail(frame_pose_outside 2 "--pose: the drone lies outside the walls or inside an obstacle"
                ${sim} frame --room ${rooms}/paper.json --pose 9,1,0 --out ${out}/frame/x.png)
sim_expect_fail(frame_pose_obstacle 2 "--pose: the drone lies outside the walls or inside an obstacle"
                ${sim} frame --room ${rooms}/obstacles.json --pose 2.0,3.75,0 --out ${out}/frame/x.png)
sim_expect_fail(frame_pose_text 2 "--pose: \"1,2\" must be 3 comma-separated numbers.*usage:"
                ${sim} frame --room ${rooms}/paper.json --pose 1,2 --out ${out}/frame/x.png)
sim_expect_fail(frame_pose_missing 2 "frame needs --pose" ${sim} frame --out ${out}/frame/x.png)
sim_expect_fail(frame_out_ext 2 "--out: .*x.jpg\" must name a .png or .pgm file"
                ${sim} frame --room ${rooms}/paper.json --pose 1,1,0 --out ${out}/frame/x.jpg)
sim_expect_fail(frame_out_dir 1 "cannot write .*no-such-dir/x.json"
                ${sim} frame --room ${rooms}/paper.json --pose 1,1,0 --out ${out}/no-such-dir/x.png)
sim_expect_fail(frame_room 3 "bad room file: .*bad_radius.json"
                ${sim} frame --room ${here}/rooms/bad_radius.json --pose 1,1,0 --out ${out}/frame/x.png)
sim_expect_fail(dataset_split 2 "--split: \"dev\" is not train or test"
                ${sim} dataset --rooms ${rooms}/paper.json --n 2 --split dev --out ${out}/frame/ds2)
sim_expect_fail(dataset_rooms 2 "dataset needs --rooms" ${sim} dataset --n 2 --out ${out}/frame/ds2)
sim_expect_fail(node_arg 2 "unknown or incomplete argument --bogus" ${node} --bogus)
sim_expect_fail(udpm_no_node 1 "no STM32 node acknowledged the mission within 1000 ms"
                ${sim} run --room ${rooms}/paper.json --lcm "udpm://239.255.76.67:7699?ttl=0"
                --connect-timeout-ms 1000 --duration 5 --out ${out}/fail)
set_tests_properties(sim_fail_udpm_no_node PROPERTIES FIXTURES_REQUIRED multicast)

# Fault injection (docs/sim.md, "Faults"): the parser, the shipped schedules and the gust force
# as unit tests; then every shipped schedule flown on the paper room (60 s, 0.5 m/s, seed 1):
# no collision, every fault injected, and the documented reaction of the supervisor.
scout_add_unit_test(sim_faults SOURCES test_faults.cpp LIBS scout_sim PLATFORMS host TIMEOUT 120)
target_compile_definitions(sim_faults PRIVATE SCOUT_ROOMS_DIR="${rooms}"
                                              SCOUT_FAULTS_DIR="${SCOUT_ROOT}/faults")
set_tests_properties(sim_faults PROPERTIES LABELS "unit;host;sim")
set(fault_dir ${SCOUT_ROOT}/faults)
function(sim_fault name schedule)
  cmake_parse_arguments(F "TWICE" "" "ARGS;CHECKS" ${ARGN})
  add_test(NAME sim_fault_${name}
           COMMAND ${CMAKE_COMMAND} -DSIM=${sim} -DROOM=${rooms}/paper.json
                   -DSCHEDULE=${fault_dir}/${schedule}.json "-DARGS=--duration;60;${F_ARGS}"
                   "-DCHECKS=${F_CHECKS}" -DTWICE=${F_TWICE} -DOUT=${out}/fault_${name}
                   -P ${here}/check_faults.cmake)
  set_tests_properties(sim_fault_${name} PROPERTIES TIMEOUT 600 LABELS "sim")
endfunction()
set(fi faults.injected)
set(fe faults.supervisor_events)
sim_fault(tof_stuck tof_stuck CHECKS
          "${fi}.0.stuck_mm LESS 4000" "${fi}.0.reaction STREQUAL hover"
          "${fi}.0.reaction_s GREATER 0.75" "${fi}.0.reaction_s LESS 0.9"
          "${fi}.0.resumed_s LESS 1.6" "${fi}.1.stuck_mm LESS 4000"
          "${fi}.1.reaction STREQUAL hover" "${fi}.1.mode_after STREQUAL landed"
          "landed STREQUAL ON")
sim_fault(tof_dropout tof_dropout CHECKS
          "${fi}.0.reaction STREQUAL hover" "${fi}.0.reaction_s LESS 0.4"
          "${fi}.0.resumed_s LESS 1.2" "${fi}.1.reaction STREQUAL none"
          "${fi}.1.mode_after STREQUAL explore" "${fe}.emergency EQUAL 0" "landed STREQUAL ON")
sim_fault(tof_invalid tof_invalid CHECKS
          "${fi}.0.reaction STREQUAL none" "${fi}.1.reaction STREQUAL hover"
          "${fi}.1.reaction_s LESS 0.4" "${fe}.mode_changes.3.to STREQUAL land"
          "${fe}.mode_changes.3.t_s GREATER 26.9" "${fe}.mode_changes.3.t_s LESS 27.2"
          "${fi}.1.mode_after STREQUAL landed" "landed STREQUAL ON")
sim_fault(estimate_drift estimate_drift CHECKS
          "${fi}.0.reaction STREQUAL none" "${fi}.0.max_offset_m GREATER 2.2"
          "${fi}.0.max_offset_m LESS 2.45" "${fe}.hover EQUAL 0")
sim_fault(estimate_jump estimate_jump CHECKS
          "${fi}.0.reaction STREQUAL none" "${fi}.0.max_offset_m GREATER 1.8"
          "${fi}.1.reaction STREQUAL hover" "${fi}.1.reaction_s LESS 0.05"
          "${fi}.1.resumed_s LESS 0.6" "faults.firmware.input_faults EQUAL 25"
          "${fe}.emergency EQUAL 0")
sim_fault(link_silent link_silent ARGS --detector oracle CHECKS
          "${fi}.0.reaction STREQUAL none" "faults.link.gap8_stale_events EQUAL 1"
          "faults.link.gap8_stale_at_end STREQUAL OFF" "${fe}.hover EQUAL 0")
sim_fault(link_corrupt link_corrupt TWICE ARGS --detector oracle CHECKS
          "${fi}.0.reaction STREQUAL none" "faults.link.bad_checksum GREATER 0"
          "faults.link.frames_ok GREATER 0" "${fe}.hover EQUAL 0")
sim_fault(link_duplicate link_duplicate ARGS --detector oracle CHECKS
          "${fi}.0.reaction STREQUAL none" "faults.link.gap8_reboots EQUAL 0"
          "faults.link.bad_checksum EQUAL 0" "${fe}.hover EQUAL 0")
sim_fault(link_flood link_flood ARGS --detector oracle CHECKS
          "${fi}.0.reaction STREQUAL none" "faults.link.garbage_bytes GREATER 10000"
          "faults.link.frames_ok GREATER 0" "${fe}.hover EQUAL 0")
sim_fault(frame_late frame_late ARGS --detector oracle CHECKS
          "${fi}.0.reaction STREQUAL none" "${fi}.1.reaction STREQUAL none"
          "faults.link.boxes_no_pose GREATER 0" "faults.link.boxes_mapped GREATER 0")
sim_fault(battery_sag battery_sag CHECKS
          "${fi}.0.reaction STREQUAL none" "${fi}.0.min_battery_v LESS 3.2"
          "${fi}.1.reaction STREQUAL land" "${fi}.1.reaction_s GREATER 3.7"
          "${fi}.1.reaction_s LESS 4.0" "landed STREQUAL ON")
sim_fault(gust gust CHECKS "${fi}.0.reaction STREQUAL none" "${fi}.1.reaction STREQUAL none")
sim_fault(gust_crazyflie gust ARGS --drone crazyflie CHECKS
          "${fi}.0.reaction STREQUAL none" "${fi}.1.reaction STREQUAL none")
sim_fault(stm32_restart stm32_restart CHECKS
          "${fi}.0.reaction STREQUAL takeoff" "${fi}.0.reaction_s GREATER_EQUAL 1.0"
          "${fi}.0.reaction_s LESS 1.05" "${fi}.0.resumed_s LESS 2.0" "${fe}.restarts EQUAL 1"
          "landed STREQUAL ON" "sim_time_s LESS 64")
# Bad fault files and options: status 2, a message naming the file, the entry and the field.
sim_expect_fail(faults_json 2 "bad fault file: .*bad_json.json: invalid JSON"
                ${sim} run --faults ${here}/faults/bad_json.json --out ${out}/fail)
sim_expect_fail(faults_kind 2 "bad_kind.json: faults\\[1\\]: kind: \"tof_melt\" is not a fault kind"
                ${sim} run --faults ${here}/faults/bad_kind.json --out ${out}/fail)
sim_expect_fail(faults_sensor 2
                "bad_sensor.json: faults\\[0\\] \\(tof_dropout\\): sensor: \"middle\" is not front"
                ${sim} run --faults ${here}/faults/bad_sensor.json --out ${out}/fail)
sim_expect_fail(faults_range 2
                "bad_range.json: faults\\[0\\] \\(gust\\): force_n: 3 is out of range \\(0, 1\\]"
                ${sim} run --faults ${here}/faults/bad_range.json --out ${out}/fail)
sim_expect_fail(faults_field 2
                "bad_field.json: faults\\[0\\] \\(battery_sag\\): volts: not a field of battery_sag"
                ${sim} run --faults ${here}/faults/bad_field.json --out ${out}/fail)
sim_expect_fail(faults_missing 2 "no-such.json: cannot open fault file"
                ${sim} run --faults ${here}/faults/no-such.json --out ${out}/fail)
sim_expect_fail(faults_link_detector 2
                "--faults .*link_silent.json: link faults need --detector oracle or cnn"
                ${sim} run --faults ${fault_dir}/link_silent.json --out ${out}/fail)

# Processor in the loop (docs/sim.md, "Processor in the loop"): the PIL messages, and missions
# flown by the bare-metal image under qemu-system-arm (--node qemu) against the host node: the
# same trajectory.csv and summary.json bytes. Skipped only when this build has no image.
if(TARGET explore_pil)
  scout_add_unit_test(sim_pil_msg SOURCES test_pil_msg.c LIBS explore_pil PLATFORMS host
                      TIMEOUT 60)
  set_tests_properties(sim_pil_msg PROPERTIES LABELS "unit;host;sim")
endif()
function(sim_pil name policy duration)
  add_test(NAME sim_pil_${name}
           COMMAND ${CMAKE_COMMAND} -DSIM=${sim} "-DIMAGE=${SCOUT_PIL_IMAGE}"
                   -DROOM=${rooms}/paper.json -DPOLICY=${policy} -DSPEED=0.5 -DSEED=1
                   -DDURATION=${duration} ${ARGN} -DOUT=${out}/pil_${name}
                   -P ${here}/check_pil.cmake)
  set_tests_properties(sim_pil_${name} PROPERTIES TIMEOUT 300 LABELS "sim"
                                                  SKIP_REGULAR_EXPRESSION "PIL SKIPPED")
endfunction()
sim_pil(random_oracle random 15 -DDETECTOR=oracle)  # the GAP8 link and the target map too
foreach(p wall spiral rotate frontier)
  sim_pil(${p} ${p} 10)
endforeach()
# Faults through the bridge: a corrupted GAP8 link (the firmware's decoder counters) and a
# restart of the STM32 (a second mission on the same image).
sim_pil(link_corrupt random 15 -DDETECTOR=oracle -DFAULTS=${here}/faults/pil_link_corrupt.json)
sim_pil(restart random 12 -DFAULTS=${here}/faults/pil_restart.json)
if(SCOUT_PIL_IMAGE)
  # A missing image or emulator, an emulator that dies, stalls or sends what is not a frame.
  set(pil_run ${sim} run --room ${rooms}/paper.json --duration 2 --out ${out}/fail --node qemu)
  sim_expect_fail(pil_no_image 1 "no processor-in-the-loop image at .*no-such.elf"
                  ${pil_run} --qemu-image ${out}/no-such.elf)
  sim_expect_fail(pil_no_qemu 1 "cannot run .*no-such-qemu: No such file or directory"
                  ${pil_run} --qemu-bin ${out}/no-such-qemu)
  # (a JSON file as the kernel: QEMU runs it and aborts with a lockup)
  sim_expect_fail(pil_qemu_dies 1 "QEMU (exited with status|was killed by signal) .*while the bridge was waiting"
                  ${pil_run} --qemu-image ${rooms}/paper.json)
  sim_expect_fail(pil_stall 1 "sent no HELLO of the firmware's start within 300 ms \\(stalled\\)"
                  ${pil_run} --qemu-bin ${here}/pil_stall.sh --connect-timeout-ms 300)
  sim_expect_fail(pil_bad_bytes 1 "bad bytes from QEMU while waiting for the HELLO"
                  ${pil_run} --qemu-bin ${here}/pil_chatter.sh)
endif()
sim_expect_fail(pil_image_option 2 "--qemu-image and --qemu-bin need --node qemu"
                ${sim} run --qemu-image x.elf --out ${out}/fail)
