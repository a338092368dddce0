wmr_add_gtest(wmr_mcap_test LABEL unit
  SOURCES crc32_test.cc
          file_io_test.cc
          round_trip_test.cc
          robustness_test.cc
          sample_recording.cc
  LIBS wmr::mcap)

# wmr-mcap's core: Diagnose (doctor), Recover, Inspect (info), in process.
wmr_add_gtest(wmr_mcap_repair_test LABEL unit
  SOURCES cut_cases.cc
          doctor_test.cc
          recover_test.cc
          sample_recording.cc
  LIBS wmr::mcap)
# The robustness test patches raw records with the library's internal encoders.
target_include_directories(wmr_mcap_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)

# Writes a deterministic recording for the cross-check with the official JavaScript reader.
add_executable(wmr-mcap-selftest selftest_main.cc sample_recording.cc)
target_link_libraries(wmr-mcap-selftest PRIVATE wmr::mcap wmr::build_options)

# Independent reader check: @mcap/core (tests/mcap-js) must read what wmr::mcap writes.
# The fixture installs the pinned npm packages (npm ci); without the registry it fails loudly.
set(mcap_js_dir ${PROJECT_SOURCE_DIR}/tests/mcap-js)
add_test(NAME mcap_js_setup COMMAND bash ${mcap_js_dir}/setup.sh)
set_tests_properties(mcap_js_setup PROPERTIES FIXTURES_SETUP mcap_js LABELS integration
                                              TIMEOUT 300)
foreach(compression IN ITEMS none zstd lz4)
  foreach(ending IN ITEMS closed crashed)
    set(name mcap_js_crosscheck_${compression}_${ending})
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND}
                     -DSELFTEST=$<TARGET_FILE:wmr-mcap-selftest>
                     -DVERIFY=${mcap_js_dir}/verify.mjs
                     -DCOMPRESSION=${compression}
                     -DENDING=${ending}
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
                     -DINFO=$<TARGET_FILE:wmr-mcap>
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/js_crosscheck.cmake)
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED mcap_js LABELS integration
                                            TIMEOUT 120)
  endforeach()
endforeach()

# wmr-mcap recover against @mcap/core: every cut of the sample's last chunk (and a few in its
# header and summary), recovered in process, read by the independent reader in one node run.
add_executable(wmr-mcap-cutcheck cutcheck_main.cc cut_cases.cc sample_recording.cc)
target_link_libraries(wmr-mcap-cutcheck PRIVATE wmr::mcap wmr::build_options)
add_test(NAME mcap_js_recover_every_cut
         COMMAND ${CMAKE_COMMAND}
                 -DCUTCHECK=$<TARGET_FILE:wmr-mcap-cutcheck>
                 -DVERIFY=${mcap_js_dir}/verify_many.mjs
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/mcap_js_recover_every_cut
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/recover_crosscheck.cmake)
set_tests_properties(mcap_js_recover_every_cut PROPERTIES FIXTURES_REQUIRED mcap_js
                                                          LABELS integration TIMEOUT 120)

# The wmr-mcap shell: exit codes, messages, OUT == FILE refused (cli_test.cmake).
add_test(NAME wmr_mcap_cli
         COMMAND ${CMAKE_COMMAND}
                 -DTOOL=$<TARGET_FILE:wmr-mcap>
                 -DSELFTEST=$<TARGET_FILE:wmr-mcap-selftest>
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/wmr_mcap_cli
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
set_tests_properties(wmr_mcap_cli PROPERTIES LABELS integration TIMEOUT 60)
