# wmr-latency (issue 6): DDS round-trip latency between two processes, over the shipped profiles,
# with the raw UDP and bare Fast DDS baselines. latency.idl is compiled by fastddsgen at build
# time, like idl/; nothing generated is committed.
if(NOT WMR_BUILD_DDS)
  return()
endif()

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Threads REQUIRED)
find_program(WMR_FASTDDSGEN fastddsgen REQUIRED)

set(wmr_latency_gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(wmr_latency_gen_dir ${wmr_latency_gen_root}/wmr/latency)
set(wmr_latency_gen_outputs
    ${wmr_latency_gen_dir}/latency.h
    ${wmr_latency_gen_dir}/latency.cxx
    ${wmr_latency_gen_dir}/latencyPubSubTypes.h
    ${wmr_latency_gen_dir}/latencyPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${wmr_latency_gen_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${wmr_latency_gen_dir}
  COMMAND ${WMR_FASTDDSGEN} -replace -d ${wmr_latency_gen_dir}
          ${CMAKE_CURRENT_SOURCE_DIR}/latency.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/latency.idl
  COMMENT "fastddsgen: generating the wmr::latency payload types from latency/latency.idl"
  VERBATIM)

# The generated payload types (no wmr-hil code: the bare Fast DDS baseline links them too).
add_library(wmr_latency_idl
  ${wmr_latency_gen_dir}/latency.cxx
  ${wmr_latency_gen_dir}/latencyPubSubTypes.cxx)
add_library(wmr::latency_idl ALIAS wmr_latency_idl)
target_include_directories(wmr_latency_idl PUBLIC $<BUILD_INTERFACE:${wmr_latency_gen_root}>)
target_link_libraries(wmr_latency_idl PUBLIC fastcdr fastrtps PRIVATE wmr::build_options)

# Pure: statistics, the loop budget's arithmetic (budget.cpp), report formatting. No DDS.
add_library(wmr_latency_report
  src/stats.hpp
  src/stats.cpp
  src/budget.hpp
  src/budget.cpp)
target_include_directories(wmr_latency_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wmr_latency_report PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE wmr::metrics wmr::build_options)

add_executable(wmr-latency
  src/main.cpp
  src/command_line.hpp
  src/command_line.cpp
  src/options.hpp
  src/options.cpp
  src/dds_peer.hpp
  src/dds_peer.cpp
  src/udp_peer.hpp
  src/udp_peer.cpp
  src/proc_stats.hpp
  src/proc_stats.cpp
  src/orchestrator.hpp
  src/orchestrator.cpp
  src/subcommands.hpp
  src/budget_main.cpp
  src/wakeup.cpp)
# --echo controller's default scenario lives in the source tree.
target_compile_definitions(wmr-latency PRIVATE WMR_LATENCY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(wmr-latency PRIVATE wmr_latency_report wmr::latency_idl wmr::dds wmr::idl
                      wmr::recorder_io wmr::app wmr::loop nlohmann_json::nlohmann_json
                      Threads::Threads wmr::build_options)

# The bare Fast DDS baseline: the same XML file and profiles, no wmr-hil code (only the
# generated message types).
add_executable(wmr-latency-bare-dds bare_dds_pingpong.cpp)
target_link_libraries(wmr-latency-bare-dds PRIVATE wmr::idl wmr::latency_idl
                      nlohmann_json::nlohmann_json Threads::Threads wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_latency_stats_test LABEL unit
    SOURCES test/stats_test.cpp
    LIBS wmr_latency_report)
  wmr_add_gtest(wmr_latency_budget_test LABEL unit
    SOURCES test/budget_test.cpp
    LIBS wmr_latency_report)

  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  foreach(script quick_json netns_veth)
    add_test(NAME it_latency_${script}
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/latency/${script}.py)
    # Timed ping-pongs (scripts/test.sh may rerun each once, by name).
    set_tests_properties(it_latency_${script} PROPERTIES LABELS "integration;realtime" TIMEOUT 90
                         SKIP_RETURN_CODE 77
                         ENVIRONMENT "WMR_LATENCY=$<TARGET_FILE:wmr-latency>")
  endforeach()
  # Chains: the real wmr-controller as the echo, directly and through a relay (domains 108-117).
  if(TARGET wmr-controller)
    add_test(NAME it_latency_multihop
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/latency/multihop.py)
    set_tests_properties(it_latency_multihop PROPERTIES LABELS "integration;realtime" TIMEOUT 60
      ENVIRONMENT "WMR_LATENCY=$<TARGET_FILE:wmr-latency>;WMR_CONTROLLER=$<TARGET_FILE:wmr-controller>")
  endif()
  # The loop budget of a 5 s real-time session recorded by wmr-hil (domain 190).
  add_test(NAME it_latency_budget
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/budget_session.py)
  set_tests_properties(it_latency_budget PROPERTIES LABELS "integration;realtime" TIMEOUT 40
    ENVIRONMENT "WMR_LATENCY=$<TARGET_FILE:wmr-latency>;WMR_HIL=$<TARGET_FILE:wmr-hil>;\
WMR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
