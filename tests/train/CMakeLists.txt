# tools/train end to end (TensorFlow in build/venv: tools/nn/venv.sh --train). CI installs it
# and tools/ci/test.sh fails when it is missing, so the test is never silently absent there.
set(SCOUT_VENV_PYTHON ${SCOUT_ROOT}/build/venv/bin/python)
if(EXISTS ${SCOUT_VENV_PYTHON})
  execute_process(COMMAND ${SCOUT_VENV_PYTHON} -c "import tensorflow, ai_edge_litert, tflite"
                  RESULT_VARIABLE tf_missing OUTPUT_QUIET ERROR_QUIET)
endif()
if(EXISTS ${SCOUT_VENV_PYTHON} AND tf_missing EQUAL 0)
  add_test(NAME train_tools COMMAND ${SCOUT_VENV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_train.py
                                    $<TARGET_FILE:scout-nn> ${SCOUT_ROOT})
  set_tests_properties(train_tools PROPERTIES TIMEOUT 1800 LABELS "train")
else()
  message(STATUS "train: TensorFlow not in build/venv: train_tools not registered")
endif()
