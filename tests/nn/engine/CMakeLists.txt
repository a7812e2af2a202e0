# Engine tests: the loader (every malformed-field class), the planner, and the engine on the
# committed tiny SSD (tests/nn/engine/golden, from tools/nn/make_test_model.py): reference path
# bit-exact with TFLite BUILTIN_REF, tiled path == reference. Host and RV32 (qemu-riscv32).
if(SCOUT_PLATFORM STREQUAL "stm32")
  return() # the engine is GAP8/host code
endif()
set(golden ${CMAKE_CURRENT_SOURCE_DIR}/golden)
add_library(nn_engine_golden OBJECT ${golden}/ssd_tiny_data.c ${golden}/synthetic_data.c)
target_include_directories(nn_engine_golden PUBLIC ${golden})
if(SCOUT_PLATFORM STREQUAL "host")
  set(cluster_port nn_port_host)
  set(cluster_src "")
else()
  set(cluster_port "")
  set(cluster_src ${SCOUT_ROOT}/gap8_accel/port/baremetal/nn_cluster_baremetal.c)
endif()
scout_add_unit_test(test_nn_model SOURCES test_nn_model.c LIBS nn nn_engine_golden
                    PLATFORMS host gap8)
scout_add_unit_test(test_nn_engine SOURCES test_nn_engine.c ${cluster_src}
                    LIBS nn nn_engine_golden ${cluster_port} PLATFORMS host gap8 TIMEOUT 600)

# Full-model comparison with TFLite (ai-edge-litert): registered only where build/venv has it.
set(SCOUT_VENV_PYTHON ${SCOUT_ROOT}/build/venv/bin/python)
if(SCOUT_PLATFORM STREQUAL "host" AND EXISTS ${SCOUT_VENV_PYTHON})
  execute_process(COMMAND ${SCOUT_VENV_PYTHON} -c "import ai_edge_litert, tflite, flatbuffers"
                  RESULT_VARIABLE litert_missing OUTPUT_QUIET ERROR_QUIET)
  if(litert_missing EQUAL 0)
    foreach(m ssd_tiny ssd_tiny_pp ssd_tiny_float ssd_050)
      if(EXISTS ${SCOUT_ROOT}/models/${m}.tflite)
        foreach(path reference tiled)
          add_test(NAME nn_compare_tflite_${m}_${path}
                   COMMAND ${SCOUT_VENV_PYTHON} ${SCOUT_ROOT}/tools/nn/compare_tflite.py
                           ${SCOUT_ROOT}/models/${m}.tflite --scout $<TARGET_FILE:scout-nn>
                           --inputs 2 --path ${path} --threads 8 --quiet)
          set_tests_properties(nn_compare_tflite_${m}_${path} PROPERTIES TIMEOUT 900 LABELS "compare")
        endforeach()
        # The portable kernels alone (what the GAP8 runs), reference path on one thread.
        add_test(NAME nn_compare_tflite_${m}_refkernels
                 COMMAND ${SCOUT_VENV_PYTHON} ${SCOUT_ROOT}/tools/nn/compare_tflite.py
                         ${SCOUT_ROOT}/models/${m}.tflite --scout $<TARGET_FILE:scout-nn>
                         --inputs 1 --path reference --threads 1 --kernels ref --quiet)
        set_tests_properties(nn_compare_tflite_${m}_refkernels PROPERTIES TIMEOUT 900 LABELS "compare")
      endif()
    endforeach()
    add_test(NAME nn_cli_tools COMMAND ${SCOUT_VENV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py
                                       $<TARGET_FILE:scout-nn> ${SCOUT_ROOT})
    set_tests_properties(nn_cli_tools PROPERTIES TIMEOUT 600 LABELS "compare")
  else()
    message(STATUS "nn: ai-edge-litert not in build/venv: TFLite comparison tests not registered")
  endif()
else()
  message(STATUS "nn: no build/venv: TFLite comparison tests not registered")
endif()

if(SCOUT_FUZZ)
  add_subdirectory(fuzz)
endif()
