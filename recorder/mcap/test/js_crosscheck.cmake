# cmake -DSELFTEST=... -DVERIFY=.../verify.mjs -DCOMPRESSION=zstd -DENDING=closed -DWORK_DIR=...
#       -P js_crosscheck.cmake
# Writes a recording with wmr-mcap-selftest, reads it with @mcap/core (verify.mjs) and requires
# both to describe it identically (JSON equality, key order aside). With -DINFO=.../wmr-mcap, also
# requires `wmr-mcap info --json` to give the same counts, times and names as @mcap/core.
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

if(DEFINED INFO)
  execute_process(COMMAND ${INFO} info --json ${file}
                  OUTPUT_VARIABLE info ERROR_VARIABLE info_err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "wmr-mcap info failed (${rc}) on ${file}: ${info_err}")
  endif()
  foreach(key complete schemas channels messages messages_per_topic first_log_time last_log_time
              metadata_names)
    string(JSON ours GET "${info}" ${key})
    string(JSON theirs GET "${actual}" ${key})
    string(JSON ours_type TYPE "${info}" ${key})
    if(ours_type STREQUAL "OBJECT" OR ours_type STREQUAL "ARRAY")
      string(JSON same EQUAL "${ours}" "${theirs}")
    else()
      set(same OFF)
      if("${ours}" STREQUAL "${theirs}")
        set(same ON)
      endif()
    endif()
    if(NOT same)
      message(FATAL_ERROR "wmr-mcap info and @mcap/core differ on ${key} of ${file}\n"
                          "  info:       ${ours}\n  @mcap/core: ${theirs}")
    endif()
  endforeach()
  message(STATUS "wmr-mcap info agrees with @mcap/core on ${file}")
endif()
