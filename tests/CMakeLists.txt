# Unit-test support: the harness plus each platform's start-up and console port.
set(support ${CMAKE_CURRENT_SOURCE_DIR}/support)
set(baremetal ${SCOUT_ROOT}/common/port/baremetal)
if(SCOUT_PLATFORM STREQUAL "host")
  add_library(scout_unit OBJECT ${support}/unit.c ${support}/unit_port_host.c)
elseif(SCOUT_PLATFORM STREQUAL "stm32")
  add_library(scout_unit OBJECT ${support}/unit.c ${support}/unit_port_semihost.c
                                ${baremetal}/cortex_m4/startup.c)
  target_link_options(scout_unit INTERFACE -nostartfiles -T${baremetal}/cortex_m4/netduinoplus2.ld)
  target_link_libraries(scout_unit INTERFACE c gcc)
else()
  enable_language(ASM)
  add_library(scout_unit OBJECT ${support}/unit.c ${support}/unit_port_rv32.c
                                ${baremetal}/rv32/crt0.S ${baremetal}/rv32/libc_min.c)
  target_link_libraries(scout_unit INTERFACE gcc)
  # Keep GCC from turning the byte loops of memcpy/memset into calls to themselves.
  set_source_files_properties(${baremetal}/rv32/libc_min.c PROPERTIES COMPILE_OPTIONS -fno-tree-loop-distribute-patterns)
endif()
target_include_directories(scout_unit PUBLIC ${support})

# Each module's tests live in a folder of their own; a module's tests are only added on the
# platforms its library is built for.
set(test_dirs common fuzz)
if(NOT SCOUT_PLATFORM STREQUAL "gap8")
  list(APPEND test_dirs explore)
endif()
if(NOT SCOUT_PLATFORM STREQUAL "stm32")
  list(APPEND test_dirs nn)
endif()
if(SCOUT_PLATFORM STREQUAL "host")
  list(APPEND test_dirs sim eval train)
endif()
foreach(dir ${test_dirs})
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
