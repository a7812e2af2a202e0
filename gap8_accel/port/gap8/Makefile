# GAP SDK build of the GAP8 application (PMSIS on FreeRTOS, Bitcraze's CPX library). Needs a
# sourced GAP SDK and a checkout of bitcraze/aideck-gap8-examples (see README.md):
#   python3 ../../../tools/nn/model_to_c.py MODEL.bin -o model_data.c --name scout_model --header model_data.h
#   make clean all run platform=board CPX_DIR=/path/to/aideck-gap8-examples/lib/cpx
ROOT := $(abspath ../../..)
CPX_DIR ?= $(ROOT)/../aideck-gap8-examples/lib/cpx
PMSIS_OS = freertos
APP = scout_gap8
APP_SRCS = main_gap8.c nn_cluster_gap8.c model_data.c \
           $(wildcard $(ROOT)/gap8_accel/src/app/*.c) \
           $(wildcard $(ROOT)/gap8_accel/src/engine/*.c) $(wildcard $(ROOT)/gap8_accel/src/kernels/*.c) \
           $(ROOT)/gap8_accel/src/x86/nn_dispatch.c $(ROOT)/gap8_accel/src/x86/nn_dispatch_model.c \
           $(filter-out %_host.c,$(wildcard $(ROOT)/common/src/*.c)) \
           $(CPX_DIR)/src/cpx.c $(CPX_DIR)/src/com.c
APP_CFLAGS += -O3 -std=gnu11 -DSCOUT_NO_DOUBLE=1 -I$(ROOT)/gap8_accel/include -I$(ROOT)/common/include \
              -I$(ROOT)/gap8_accel/src/engine -I$(CPX_DIR)/inc -I.
include $(RULES_DIR)/pmsis_rules.mk
