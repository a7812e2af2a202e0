# GAP8-side int8 inference library (libnn.a): the portable reference kernels (src/kernels), the
# model engine (src/engine) and the kernel dispatch tables (src/x86). C11, no heap, no floating
# point in kernels. Built for host and gap8.
if(SCOUT_PLATFORM STREQUAL "stm32")
  return()
endif()
file(GLOB nn_kernel_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/kernels/*.c)
file(GLOB nn_engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/engine/*.c)
# Kernel dispatch (src/x86/nn_dispatch.c, portable) and, on x86-64 hosts only, the SIMD tables
# (AVX2, AVX-512 VNNI, AVX-512, AVX-512 BW without VNNI; per-file ISA flags, chosen at run time by CPU detection, so libnn
# still runs without them).
set(nn_simd_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/x86/nn_dispatch.c
                    ${CMAKE_CURRENT_SOURCE_DIR}/src/x86/nn_dispatch_model.c)
if(SCOUT_PLATFORM STREQUAL "host" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  file(GLOB nn_simd_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/x86/*.c)
  list(FILTER nn_simd_sources EXCLUDE REGEX "/nn_dispatch(_model)?\\.c$")
  set_source_files_properties(${nn_simd_sources} PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/x86/nn_x86_conv_vnni.c PROPERTIES
                              COMPILE_OPTIONS "-mavx2;-mavx512f;-mavx512vl;-mavx512vnni")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/x86/nn_x86_conv_avx512.c
                              ${CMAKE_CURRENT_SOURCE_DIR}/src/x86/nn_x86_depthwise_avx512.c PROPERTIES
                              COMPILE_OPTIONS "-mavx2;-mavx512f;-mavx512bw;-mavx512vl;-mavx512vnni")
  # Shared by the avx512 and avx512bw tables, or only for AVX-512 CPUs without VNNI: no VNNI
  # instruction may appear in them.
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/x86/nn_x86_add_avx512.c
                              ${CMAKE_CURRENT_SOURCE_DIR}/src/x86/nn_x86_conv_gray_avx512.c
                              ${CMAKE_CURRENT_SOURCE_DIR}/src/x86/nn_x86_conv_avx512bw.c
                              ${CMAKE_CURRENT_SOURCE_DIR}/src/x86/nn_x86_depthwise_avx512bw.c PROPERTIES
                              COMPILE_OPTIONS "-mavx2;-mavx512f;-mavx512bw;-mavx512vl")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/x86/nn_dispatch.c PROPERTIES
                              COMPILE_DEFINITIONS SCOUT_NN_X86=1)
  list(APPEND nn_simd_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/x86/nn_dispatch.c
       ${CMAKE_CURRENT_SOURCE_DIR}/src/x86/nn_dispatch_model.c)
endif()
scout_add_firmware_library(nn SOURCES ${nn_kernel_sources} ${nn_engine_sources} ${nn_simd_sources}
                           PUBLIC_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include DEPS scout_common)
# The GAP8 application logic (frame -> engine -> link bytes, commands, heartbeat), portable:
# the PMSIS application (port/gap8) and the simulator's GAP8 node run it unchanged.
scout_add_firmware_library(nn_app SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/app/nn_frame.c
                           ${CMAKE_CURRENT_SOURCE_DIR}/src/app/nn_detector.c DEPS nn scout_common)
target_include_directories(nn_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/engine)
# Host-only parts (threads for the cluster emulation, CLI tools) live in port/host.
if(SCOUT_PLATFORM STREQUAL "host" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/port/host/CMakeLists.txt)
  add_subdirectory(port/host)
endif()
# Bare-metal images for the GVSOC simulator (tools/gap8/gvsoc.sh, docs/gvsoc.md).
if(SCOUT_PLATFORM STREQUAL "gap8")
  add_subdirectory(port/gvsoc)
endif()
