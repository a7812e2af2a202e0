# COCO evaluation (tools/eval, docs/detector.md "Evaluation"), host only: coco_map.py against
# pycocotools' COCOeval, and evaluate.py end to end (a rendered set through TFLite and the
# engine on models/ssd_050.tflite). They run in build/venv (tools/nn/venv.sh installs
# tools/nn/requirements-runtime.txt, pycocotools included); a Python without pycocotools or
# ai-edge-litert fails them instead of skipping them.
if(NOT SCOUT_PLATFORM STREQUAL "host")
  return()
endif()
set(eval_python ${SCOUT_ROOT}/build/venv/bin/python)
if(NOT EXISTS ${eval_python})
  find_program(SCOUT_EVAL_PYTHON3 NAMES python3)
  set(eval_python ${SCOUT_EVAL_PYTHON3})
  message(STATUS "eval: no build/venv: the eval tests run ${eval_python} and fail without pycocotools")
endif()
add_test(NAME eval_coco_map
         COMMAND ${eval_python} ${CMAKE_CURRENT_SOURCE_DIR}/test_coco_map.py ${SCOUT_ROOT})
set_tests_properties(eval_coco_map PROPERTIES TIMEOUT 300 LABELS "eval")
if(TARGET scout-sim AND TARGET scout-nn)
  add_test(NAME eval_evaluate
           COMMAND ${eval_python} ${CMAKE_CURRENT_SOURCE_DIR}/test_evaluate.py ${SCOUT_ROOT}
                   $<TARGET_FILE:scout-sim> $<TARGET_FILE:scout-nn>)
  set_tests_properties(eval_evaluate PROPERTIES TIMEOUT 900 LABELS "eval")
endif()
