# Bare-metal GAP8 images for GreenWaves' simulator GVSOC (ai_deck): start-up, linker script,
# console / exit / performance counters and the engine bench (docs/gvsoc.md). Built by the gap8
# preset (so that CI compiles it with Debian's riscv64-unknown-elf-gcc); run only by
# tools/gap8/gvsoc.sh, which needs a GVSOC built from a gap_sdk checkout.
#   SCOUT_GVSOC_MODEL: the model image embedded (default models/synthetic_ops.bin)
#   SCOUT_GVSOC_INPUT: its int8 input tensor, raw bytes (default: none; the image then reports
#                      that the input does not match the model)
#   SCOUT_GVSOC_CORES: 0 (default) the reference path on the fabric controller; 1..8 the tiled
#                      path on that many cluster cores
set(SCOUT_GVSOC_MODEL "${SCOUT_ROOT}/models/synthetic_ops.bin" CACHE FILEPATH "GVSOC bench model")
set(SCOUT_GVSOC_INPUT "" CACHE FILEPATH "GVSOC bench input (raw int8 tensor)")
set(SCOUT_GVSOC_CORES 0 CACHE STRING "GVSOC bench: 0 = fabric controller, 1..8 = cluster cores")
enable_language(ASM)
set(blob_dir ${CMAKE_CURRENT_BINARY_DIR}/blobs)
configure_file(${SCOUT_GVSOC_MODEL} ${blob_dir}/gvsoc_model.bin COPYONLY)
if(SCOUT_GVSOC_INPUT)
  configure_file(${SCOUT_GVSOC_INPUT} ${blob_dir}/gvsoc_input.bin COPYONLY)
else()
  file(WRITE ${blob_dir}/gvsoc_input.bin "")
endif()

set(rt ${CMAKE_CURRENT_SOURCE_DIR})
add_library(gvsoc_rt OBJECT ${rt}/crt0.S ${rt}/gvsoc_cluster_crt.S ${rt}/gvsoc_rt.c ${SCOUT_ROOT}/common/port/baremetal/rv32/libc_min.c)
target_include_directories(gvsoc_rt PUBLIC ${rt})
# CSR instructions need Zicsr with GCC 12's default ISA specification.
target_compile_options(gvsoc_rt PRIVATE -march=rv32imc_zicsr)
set_source_files_properties(${SCOUT_ROOT}/common/port/baremetal/rv32/libc_min.c PROPERTIES
                            COMPILE_OPTIONS -fno-tree-loop-distribute-patterns)
target_link_options(gvsoc_rt INTERFACE -nostartfiles -T${rt}/gvsoc.ld -Wl,--no-warn-rwx-segments)
target_link_libraries(gvsoc_rt INTERFACE gcc)

add_executable(nn_gvsoc_bench ${rt}/gvsoc_bench.c ${rt}/gvsoc_blobs.S
                              ${rt}/nn_cluster_gvsoc.c)
set_target_properties(nn_gvsoc_bench PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${rt}/gvsoc.ld)
set_source_files_properties(${rt}/gvsoc_blobs.S PROPERTIES OBJECT_DEPENDS
                            "${blob_dir}/gvsoc_model.bin;${blob_dir}/gvsoc_input.bin"
                            COMPILE_OPTIONS "-Wa,-I${blob_dir}")
target_link_libraries(nn_gvsoc_bench PRIVATE gvsoc_rt nn scout_common)
target_compile_definitions(nn_gvsoc_bench PRIVATE GVSOC_BENCH_CORES=${SCOUT_GVSOC_CORES})
