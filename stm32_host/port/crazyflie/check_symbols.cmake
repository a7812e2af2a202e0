# Checks the relocatable Crazyflie app object: it defines appMain and its only undefined symbols
# are the firmware API declared in fw_api/crazyflie_fw_api.h (plus memset / memcpy from the C library).
# Arguments: -DNM=<nm tool> -DOBJ=<object>
cmake_minimum_required(VERSION 3.25)
set(allowed commanderRelaxPriority commanderSetSetpoint consolePrintf cpxRegisterAppMessageHandler
            logGetFloat logGetUint logGetVarId pmGetBatteryVoltage vTaskDelay xTaskGetTickCount
            memset memcpy)
execute_process(COMMAND ${NM} -u ${OBJ} OUTPUT_VARIABLE undef RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${OBJ}")
endif()
string(REGEX MATCHALL "U [A-Za-z_0-9]+" lines "${undef}")
set(bad "")
foreach(l ${lines})
  string(SUBSTRING "${l}" 2 -1 sym)
  message("undefined: ${sym}")
  if(NOT sym IN_LIST allowed)
    list(APPEND bad ${sym})
  endif()
endforeach()
execute_process(COMMAND ${NM} ${OBJ} OUTPUT_VARIABLE defs)
if(NOT defs MATCHES " T appMain")
  message(FATAL_ERROR "appMain is not defined in ${OBJ}")
endif()
if(bad)
  message(FATAL_ERROR "symbols outside the firmware API: ${bad}")
endif()
message("app object links: appMain defined, only firmware API symbols undefined")
