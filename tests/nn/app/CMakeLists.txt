# The GAP8 application (gap8_accel/src/app: nn_frame, nn_detector) on the committed tiny SSD:
# frame -> link bytes -> decoder = nn_engine_detect, threshold, commands, heartbeat. Host and
# RV32 (qemu-riscv32).
if(SCOUT_PLATFORM STREQUAL "stm32")
  return()
endif()
if(SCOUT_PLATFORM STREQUAL "host")
  set(cluster_port nn_port_host)
  set(cluster_src "")
else()
  set(cluster_port "")
  set(cluster_src ${SCOUT_ROOT}/gap8_accel/port/baremetal/nn_cluster_baremetal.c)
endif()
scout_add_unit_test(test_nn_detector SOURCES test_nn_detector.c ${cluster_src}
                    LIBS nn_app nn nn_engine_golden ${cluster_port} PLATFORMS host gap8
                    TIMEOUT 600)
