# The processor-in-the-loop image (README.md): the exploration library, the target map and the
# GAP8 link dispatch on a bare-metal STM32F405, talking PIL messages over USART1.
#   stm32 builds: the image itself, scout-pil.elf.
#   host builds with the simulator: the same image through a nested stm32 build of this source
#   tree (ExternalProject, when arm-none-eabi-gcc is installed), for scout-sim run --node qemu;
#   SCOUT_PIL_IMAGE is its path ("" when it is not built).
set(SCOUT_PIL_IMAGE "" CACHE INTERNAL "processor-in-the-loop image (scout-sim --node qemu)")

if(SCOUT_PLATFORM STREQUAL "stm32")
  set(ld ${CMAKE_CURRENT_SOURCE_DIR}/stm32f405.ld)
  add_executable(scout-pil src/startup.c src/semihost.c src/usart.c src/pil_fw.c src/main.c)
  set_target_properties(scout-pil PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${ld})
  target_link_libraries(scout-pil PRIVATE explore_pil explore scout_common c gcc)
  target_link_options(scout-pil PRIVATE -nostartfiles -T${ld} -Wl,-Map=scout-pil.map)
  add_custom_command(TARGET scout-pil POST_BUILD COMMAND ${CMAKE_SIZE} $<TARGET_FILE:scout-pil>
                     VERBATIM)
  set(SCOUT_PIL_IMAGE "${CMAKE_CURRENT_BINARY_DIR}/scout-pil.elf" CACHE INTERNAL "")
  return()
endif()

if(NOT SCOUT_PLATFORM STREQUAL "host" OR NOT SCOUT_BUILD_SIM OR SCOUT_FUZZ)
  return()
endif()
find_program(SCOUT_ARM_GCC arm-none-eabi-gcc)
if(NOT SCOUT_ARM_GCC)
  message(STATUS "baremetal: no arm-none-eabi-gcc: the processor-in-the-loop image is not "
                 "built (scout-sim run --node qemu needs --qemu-image)")
  return()
endif()
# newlib-nano (libnewlib-arm-none-eabi) too: without it the nested build would fail the host's.
execute_process(COMMAND ${SCOUT_ARM_GCC} -print-file-name=nano.specs
                OUTPUT_VARIABLE nano_specs OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT IS_ABSOLUTE "${nano_specs}")
  message(STATUS "baremetal: arm-none-eabi-gcc has no newlib-nano: the processor-in-the-loop "
                 "image is not built (scout-sim run --node qemu needs --qemu-image)")
  return()
endif()
include(ExternalProject)
set(pil_dir ${CMAKE_BINARY_DIR}/pil-stm32)
set(pil_image ${pil_dir}/stm32_host/port/baremetal/scout-pil.elf)
ExternalProject_Add(scout_pil_image
  SOURCE_DIR ${SCOUT_ROOT}
  BINARY_DIR ${pil_dir}
  CMAKE_GENERATOR ${CMAKE_GENERATOR}
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${SCOUT_ROOT}/cmake/toolchain-stm32.cmake
             -DCMAKE_BUILD_TYPE=MinSizeRel
  BUILD_COMMAND ${CMAKE_COMMAND} --build ${pil_dir} --target scout-pil
  BUILD_BYPRODUCTS ${pil_image}
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  STEP_TARGETS build)
set(SCOUT_PIL_IMAGE "${pil_image}" CACHE INTERNAL "")
