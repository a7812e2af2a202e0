# CI build of the Crazyflie app: the real firmware is not available here, so the app sources are
# compiled against fw_api/ (the part of the crazyflie-firmware 2026.08 headers the app uses, field
# for field; src/fw_layout.h checks the layout) and linked with libexplore.a into one relocatable
# object (and, as Kbuild does, with src/explore_lib.c), whose undefined symbols and PARAM / LOG
# sections the scout_app_symbols(_kbuild) tests check against what a real firmware build gives.
set(fw_api ${CMAKE_CURRENT_SOURCE_DIR}/fw_api)

add_library(scout_cf_app STATIC src/scout_app.c)
target_include_directories(scout_cf_app PRIVATE ${fw_api})
target_link_libraries(scout_cf_app PUBLIC explore)

# The single-file form that Kbuild compiles must build too.
add_library(scout_cf_unity OBJECT src/explore_lib.c)
target_include_directories(scout_cf_unity PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../include
                                                  ${SCOUT_ROOT}/common/include)

if(SCOUT_PLATFORM STREQUAL "stm32")
  set(cpu -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
  # The app with libexplore.a (what CMake links) ...
  set(reloc ${CMAKE_BINARY_DIR}/lib/scout_cf_app.o)
  add_custom_command(
    OUTPUT ${reloc}
    COMMAND ${CMAKE_C_COMPILER} ${cpu} -nostdlib -r -Wl,--whole-archive
            $<TARGET_FILE:scout_cf_app> -Wl,--no-whole-archive $<TARGET_FILE:explore>
            $<TARGET_FILE:scout_common> -o ${reloc}
    DEPENDS scout_cf_app explore scout_common
    COMMENT "Linking the Crazyflie app with libexplore.a (relocatable)"
    VERBATIM)
  # ... and the two objects Kbuild links into the firmware (the app and explore_lib.c whole).
  set(reloc_kbuild ${CMAKE_BINARY_DIR}/lib/scout_cf_kbuild.o)
  add_custom_command(
    OUTPUT ${reloc_kbuild}
    COMMAND ${CMAKE_C_COMPILER} ${cpu} -nostdlib -r -Wl,--whole-archive
            $<TARGET_FILE:scout_cf_app> -Wl,--no-whole-archive $<TARGET_OBJECTS:scout_cf_unity>
            -o ${reloc_kbuild}
    DEPENDS scout_cf_app scout_cf_unity $<TARGET_OBJECTS:scout_cf_unity>
    COMMENT "Linking the Crazyflie app with explore_lib.c (relocatable, as Kbuild does)"
    VERBATIM COMMAND_EXPAND_LISTS)
  add_custom_target(scout_cf_app_reloc ALL DEPENDS ${reloc} ${reloc_kbuild})
  foreach(form app kbuild)
    if(form STREQUAL "app")
      set(name scout_app_symbols)
      set(obj ${reloc})
    else()
      set(name scout_app_symbols_kbuild)
      set(obj ${reloc_kbuild})
    endif()
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DOBJDUMP=${CMAKE_OBJDUMP}
                     -DOBJCOPY=${CMAKE_OBJCOPY} -DOBJ=${obj}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)
    set_tests_properties(${name} PROPERTIES LABELS "stm32")
  endforeach()
endif()
