# Cross-process scenarios: real processes over loopback DDS, driven by Python (stdlib only).
if(NOT BUILD_TESTING OR NOT WMR_BUILD_DDS)
  return()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# wmr-intruder: a participant that tries to write wmr/command (tests/integration/security_*.py).
add_executable(wmr-intruder intruder/intruder_main.cpp)
target_link_libraries(wmr-intruder PRIVATE wmr::dds wmr::app wmr::build_options)

function(wmr_add_integration_test name script)
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/integration/${script})
  set_tests_properties(${name} PROPERTIES LABELS integration TIMEOUT 180
                       ENVIRONMENT "WMR_BUILD_DIR=${PROJECT_BINARY_DIR}")
endfunction()

wmr_add_integration_test(it_kill_controller kill_controller.py)
wmr_add_integration_test(it_missing_controller missing_controller.py)
wmr_add_integration_test(it_lockstep_matches_sim lockstep_matches_sim.py)
wmr_add_integration_test(it_realtime_session realtime_session.py)
wmr_add_integration_test(it_session_missing_component session_missing_component.py)
wmr_add_integration_test(it_lockstep_stalled_reader lockstep_stalled_reader.py)
set_tests_properties(it_lockstep_stalled_reader PROPERTIES FIXTURES_REQUIRED mcap_js)
wmr_add_integration_test(it_loopback_only_netns loopback_only_netns.py)
wmr_add_integration_test(it_bad_input_table bad_input_table.py)
wmr_add_integration_test(it_host_stall host_stall.py)
set_tests_properties(it_loopback_only_netns PROPERTIES FIXTURES_REQUIRED mcap_js SKIP_RETURN_CODE 77)
# DDS Security (docs/SECURITY.md): each test makes its own PKI with scripts/make-pki.sh in its
# temporary folder. Domains 230-232.
wmr_add_integration_test(it_security_lockstep_matches_sim security_lockstep_matches_sim.py)
set_tests_properties(it_security_lockstep_matches_sim PROPERTIES FIXTURES_REQUIRED mcap_js)
wmr_add_integration_test(it_security_intruders security_intruders.py)
set_tests_properties(it_security_intruders PROPERTIES SKIP_RETURN_CODE 77)
wmr_add_integration_test(it_security_bad_pki security_bad_pki.py)
# Real-time (wall-clock paced) sessions: a host stall can trip their thresholds, so CI may rerun
# each of them once, by name, and says so (scripts/test.sh). Every other test runs exactly once.
set_property(TEST it_kill_controller it_realtime_session it_host_stall it_security_intruders
             APPEND PROPERTY LABELS realtime)
