# One flight with a fault schedule (docs/sim.md, "Faults"): scout-sim run --faults SCHEDULE
# ${ARGS} must succeed with zero collisions and every fault of the schedule injected (applied
# > 0), and summary.json must hold every check of CHECKS: a list of "PATH OP VALUE" with PATH a
# dotted path into summary.json (faults.injected.0.reaction; numbers index arrays) and OP one of
# STREQUAL, EQUAL, LESS, GREATER, LESS_EQUAL, GREATER_EQUAL (numbers may be reals). With
# TWICE=1 the flight is flown a second time and must give the same trajectory and fault figures.
function(fly dir)
  execute_process(COMMAND ${SIM} run --room ${ROOM} --faults ${SCHEDULE} ${ARGS} --no-pictures
                          --quiet --out ${dir}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE so ERROR_VARIABLE se)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "scout-sim run --faults ${SCHEDULE} failed with status ${rc}:\n${so}${se}")
  endif()
endfunction()

# summary.json value at a dotted path; fails the test when it is missing.
function(json_at out json path)
  string(REPLACE "." ";" keys "${path}")
  string(JSON v ERROR_VARIABLE err GET "${json}" ${keys})
  if(err)
    message(FATAL_ERROR "summary.json: ${path}: ${err}")
  endif()
  set(${out} "${v}" PARENT_SCOPE)
endfunction()

fly(${OUT}/a)
file(READ ${OUT}/a/summary.json j)
json_at(col "${j}" collisions)
if(NOT col EQUAL 0)
  message(FATAL_ERROR "${col} collisions with ${SCHEDULE}, expected none")
endif()
string(JSON n LENGTH "${j}" faults injected)
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  json_at(kind "${j}" faults.injected.${i}.kind)
  json_at(applied "${j}" faults.injected.${i}.applied)
  json_at(reaction "${j}" faults.injected.${i}.reaction)
  if(NOT applied GREATER 0)
    message(FATAL_ERROR "faults.injected.${i} (${kind}) was never applied")
  endif()
  message("faults[${i}] ${kind}: applied ${applied}, reaction ${reaction}")
endforeach()

foreach(check IN LISTS CHECKS)
  separate_arguments(parts UNIX_COMMAND "${check}")
  list(LENGTH parts np)
  if(NOT np EQUAL 3)
    message(FATAL_ERROR "bad check \"${check}\": PATH OP VALUE")
  endif()
  list(GET parts 0 path)
  list(GET parts 1 op)
  list(GET parts 2 want)
  json_at(got "${j}" ${path})
  if(NOT op MATCHES "^(STREQUAL|EQUAL|LESS|GREATER|LESS_EQUAL|GREATER_EQUAL)$")
    message(FATAL_ERROR "bad check \"${check}\": unknown operator ${op}")
  endif()
  if(NOT "${got}" ${op} "${want}")
    message(FATAL_ERROR "${path} = ${got}, expected ${op} ${want} (${SCHEDULE})")
  endif()
  message("ok: ${path} = ${got} (${op} ${want})")
endforeach()

if(TWICE)
  fly(${OUT}/b)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/a/trajectory.csv
                          ${OUT}/b/trajectory.csv RESULT_VARIABLE differ)
  file(READ ${OUT}/b/summary.json j2)
  string(JSON f1 GET "${j}" faults)
  string(JSON f2 GET "${j2}" faults)
  if(NOT differ EQUAL 0 OR NOT f1 STREQUAL f2)
    message(FATAL_ERROR "two flights with ${SCHEDULE} and the same seed differ")
  endif()
  message("the same seed twice: identical trajectory.csv and fault figures")
endif()
