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
# A session across two network namespaces through a Discovery Server, the controller kind
# external (launcher/README.md, docs/TWO-HOSTS.md); domains 64-66, about 45 s.
wmr_add_integration_test(it_external_controller_netns external_controller_netns.py)
set_tests_properties(it_external_controller_netns PROPERTIES FIXTURES_REQUIRED mcap_js
                     SKIP_RETURN_CODE 77 LABELS "integration;realtime" TIMEOUT 300)
# One component's fault in the middle of a real-time wmr-hil session, and the launcher's own
# SIGKILL (launcher/README.md, "Faults and restarts"): one case per test, domains 130-137, about
# 16 s each. The bridge case needs the serial bridge and its emulator.
function(wmr_add_fault_test name script case)
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/integration/${script}
           ${case})
  set_tests_properties(${name} PROPERTIES LABELS "integration;realtime" TIMEOUT 120
                       ENVIRONMENT "WMR_BUILD_DIR=${PROJECT_BINARY_DIR}")
endfunction()
set(wmr_fault_cases controller-kill controller-stop plant-kill plant-stop recorder-kill)
if(TARGET wmr-serial-bridge AND TARGET wmr-board-sim)
  list(APPEND wmr_fault_cases bridge-kill)
endif()
foreach(case IN LISTS wmr_fault_cases)
  string(REPLACE "-" "_" id ${case})
  wmr_add_fault_test(it_fault_${id} component_faults.py ${case})
  set_tests_properties(it_fault_${id} PROPERTIES FIXTURES_REQUIRED mcap_js)
endforeach()
wmr_add_fault_test(it_launcher_killed_sil launcher_killed.py sil)
set_tests_properties(it_launcher_killed_sil PROPERTIES FIXTURES_REQUIRED mcap_js)
if(TARGET wmr-serial-bridge AND TARGET wmr-board-sim)
  wmr_add_fault_test(it_launcher_killed_hil launcher_killed.py hil)
endif()


# A second wmr/command writer (the command gate's intruders): tests/tools/command_writer.cpp.
add_executable(wmr-test-command-writer tools/command_writer.cpp)
target_link_libraries(wmr-test-command-writer PRIVATE wmr::dds wmr::app CLI11::CLI11
                                                      nlohmann_json::nlohmann_json
                                                      wmr::build_options)
wmr_add_integration_test(it_command_intruders command_intruders.py)
set_property(TEST it_command_intruders APPEND PROPERTY LABELS realtime)
# The same with the serial bridge (robot role, emulated board) as the robot side.
add_test(NAME it_command_intruders_bridge
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/integration/command_intruders.py bridge)
set_tests_properties(it_command_intruders_bridge PROPERTIES LABELS "integration;realtime" TIMEOUT 180
                     ENVIRONMENT "WMR_BUILD_DIR=${PROJECT_BINARY_DIR}")

# DDS Security (docs/SECURITY.md): each test makes its own PKI with scripts/make-pki.sh in its
# temporary folder. Domains 230-232.
wmr_add_integration_test(it_security_lockstep_matches_sim security_lockstep_matches_sim.py)
set_tests_properties(it_security_lockstep_matches_sim PROPERTIES FIXTURES_REQUIRED mcap_js)
wmr_add_integration_test(it_security_intruders security_intruders.py)
set_tests_properties(it_security_intruders PROPERTIES SKIP_RETURN_CODE 77)
wmr_add_integration_test(it_security_bad_pki security_bad_pki.py)
# Live parameter tuning (issue 15): domains 160-163.
wmr_add_integration_test(it_params_lockstep_matches_sim params_lockstep_matches_sim.py)
wmr_add_integration_test(it_params_realtime_set params_realtime_set.py)

# Real-time (wall-clock paced) sessions: a host stall can trip their thresholds, so CI may rerun
# each of them once, by name, and says so (scripts/test.sh). Every other test runs exactly once.
set_property(TEST it_kill_controller it_realtime_session it_host_stall it_security_intruders
             it_params_realtime_set
             APPEND PROPERTY LABELS realtime)

# Several robots in one session (launcher/README.md "Several robots"), domains 80-81: three
# robots in lockstep against wmr-sim, and one robot's controller killed in real time.
wmr_add_integration_test(it_fleet_lockstep fleet_lockstep.py)
set_tests_properties(it_fleet_lockstep PROPERTIES FIXTURES_REQUIRED mcap_js)
wmr_add_integration_test(it_fleet_controller_kill fleet_faults.py)
set_tests_properties(it_fleet_controller_kill PROPERTIES FIXTURES_REQUIRED mcap_js
                     LABELS "integration;realtime")
# fleet_mode: instances (one wmr-plant and one wmr-controller serve every robot), domains 87-88
# and 82: three robots in lockstep against wmr-sim, and the one controller stopped, then killed
# and restarted, in real time.
wmr_add_integration_test(it_fleet_instances_lockstep fleet_instances_lockstep.py)
set_tests_properties(it_fleet_instances_lockstep PROPERTIES FIXTURES_REQUIRED mcap_js)
wmr_add_integration_test(it_fleet_instances_controller_stop fleet_instances_stop.py)
set_tests_properties(it_fleet_instances_controller_stop PROPERTIES FIXTURES_REQUIRED mcap_js
                     LABELS "integration;realtime")
wmr_add_integration_test(it_fleet_instances_controller_kill fleet_instances_kill.py)
set_tests_properties(it_fleet_instances_controller_kill PROPERTIES FIXTURES_REQUIRED mcap_js
                     LABELS "integration;realtime")
