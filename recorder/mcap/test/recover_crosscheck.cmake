# cmake -DCUTCHECK=.../wmr-mcap-cutcheck -DVERIFY=.../verify_many.mjs -DWORK_DIR=... -P recover_crosscheck.cmake
# Recovers the sample recording cut at every byte of its last chunk (wmr-mcap-cutcheck writes the
# files and what each must hold), then reads all of them with @mcap/core in one node process.
foreach(var CUTCHECK VERIFY WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "recover_crosscheck.cmake: -D${var}=... is required")
  endif()
endforeach()
find_program(NODE node REQUIRED)
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CUTCHECK} ${WORK_DIR} OUTPUT_VARIABLE out ERROR_VARIABLE err
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "wmr-mcap-cutcheck failed (${rc}): ${err}")
endif()
message(STATUS "${out}")
execute_process(COMMAND ${NODE} ${VERIFY} ${WORK_DIR}/expected.json OUTPUT_VARIABLE out
                ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "@mcap/core does not read the recovered files as expected (${rc}):\n${out}${err}")
endif()
message(STATUS "${out}")
