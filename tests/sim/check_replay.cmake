# scout-sim dataset writes a small annotated folder; scout-sim replay runs it through the GAP8
# node (MODEL) and must report every frame, the annotated boxes and one picture per frame.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${SIM} dataset --rooms ${ROOM} --n 4 --seed 5 --out ${OUT}/frames
                RESULT_VARIABLE rc OUTPUT_VARIABLE so ERROR_VARIABLE se)
message("${so}${se}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "scout-sim dataset failed with status ${rc}")
endif()
execute_process(COMMAND ${SIM} replay --frames ${OUT}/frames --model ${MODEL} --model-id 2
                        --out ${OUT}/replay --pictures
                RESULT_VARIABLE rc OUTPUT_VARIABLE so ERROR_VARIABLE se)
message("${so}${se}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "scout-sim replay failed with status ${rc}")
endif()
file(READ ${OUT}/replay/replay.json j)
string(JSON frames GET "${j}" frames)
string(JSON annotated GET "${j}" annotated_frames)
string(JSON boxes GET "${j}" boxes_total)
string(JSON n LENGTH "${j}" per_frame)
if(NOT frames EQUAL 4 OR NOT annotated EQUAL 4 OR NOT n EQUAL 4 OR boxes LESS 1)
  message(FATAL_ERROR "replay.json: ${frames} frames, ${annotated} annotated, ${n} entries, "
                      "${boxes} boxes")
endif()
file(GLOB pngs ${OUT}/replay/frames/*.png)
list(LENGTH pngs np)
if(NOT np EQUAL 4)
  message(FATAL_ERROR "${np} pictures for 4 frames")
endif()
