# cmake -DSELFTEST=... -DVERIFY=.../verify.mjs -DCOMPRESSION=zstd -DENDING=closed -DWORK_DIR=...
#       -P js_crosscheck.cmake
# Writes a recording with wmr-mcap-selftest, reads it with @mcap/core (verify.mjs) and requires
# both to describe it identically (JSON equality, key order aside).
foreach(var SELFTEST VERIFY COMPRESSION ENDING WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "js_crosscheck.cmake: -D${var}=... is required")
  endif()
endforeach()
find_program(NODE node REQUIRED)
file(MAKE_DIRECTORY ${WORK_DIR})
set(file ${WORK_DIR}/sample-${COMPRESSION}-${ENDING}.mcap)

execute_process(COMMAND ${SELFTEST} ${file} ${COMPRESSION} ${ENDING}
                OUTPUT_VARIABLE expected ERROR_VARIABLE selftest_err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "wmr-mcap-selftest failed (${rc}): ${selftest_err}")
endif()
execute_process(COMMAND ${NODE} ${VERIFY} ${file}
                OUTPUT_VARIABLE actual ERROR_VARIABLE verify_err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "verify.mjs failed (${rc}) on ${file}:\n${verify_err}\n${actual}")
endif()

string(JSON equal EQUAL "${expected}" "${actual}")
if(NOT equal)
  message(FATAL_ERROR "@mcap/core reads ${file} differently from what wmr::mcap wrote\n"
                      "  wrote: ${expected}\n  read:  ${actual}")
endif()
message(STATUS "@mcap/core agrees on ${file}: ${actual}")
