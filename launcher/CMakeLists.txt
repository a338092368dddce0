# The session launcher wmr-hil (issue 3): starts a session's processes, supervises them, and
# writes samples.csv / summary.json from what they publish. launcher/README.md.
if(NOT WMR_BUILD_DDS)
  return()
endif()

# Session files, the plan of a run, the supervisor and the GT/CS join: no participant here.
add_library(wmr_launcher_core
  include/wmr/launcher/plan.hpp
  include/wmr/launcher/session.hpp
  include/wmr/launcher/supervisor.hpp
  src/plan.cpp
  src/session.cpp
  src/supervisor.cpp)
add_library(wmr::launcher_core ALIAS wmr_launcher_core)
target_include_directories(wmr_launcher_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wmr_launcher_core PUBLIC wmr::config wmr::metrics wmr::idl wmr::app wmr::gate
                      wmr::controller_config PRIVATE wmr::build_options)

# The run: the launcher's participant, the report and RunSession, their composition.
add_library(wmr_launcher
  include/wmr/launcher/collector.hpp
  include/wmr/launcher/recorder_client.hpp
  include/wmr/launcher/report.hpp
  include/wmr/launcher/run.hpp
  include/wmr/launcher/set.hpp
  include/wmr/launcher/tool_target.hpp
  src/collector.cpp
  src/recorder_client.cpp
  src/report.cpp
  src/run.cpp
  src/set.cpp
  src/tool_target.cpp)
add_library(wmr::launcher ALIAS wmr_launcher)
target_include_directories(wmr_launcher PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wmr_launcher PUBLIC wmr::launcher_core wmr::dds wmr::scenario wmr::sample_join
                      nlohmann_json::nlohmann_json
                      PRIVATE wmr::app wmr::parameter_codec wmr::build_options)

add_executable(wmr-hil src/main.cpp)
target_link_libraries(wmr-hil PRIVATE wmr::launcher CLI11::CLI11 wmr::build_options)
# The components' executables of this build tree, when they are defined before this folder
# (WMR_COMPONENTS order); otherwise wmr-hil looks next to itself (session.hpp, FindExecutable).
foreach(entry "wmr-plant|PLANT" "wmr-controller|CONTROLLER" "wmr-record|RECORDER"
              "wmr-board-sim|BOARD_SIM" "wmr-serial-bridge|SERIAL_BRIDGE"
              "wmr-board-gpsim|BOARD_GPSIM")
  string(REPLACE "|" ";" entry "${entry}")
  list(GET entry 0 exe)
  list(GET entry 1 macro)
  string(REPLACE "-" "_" exe_underscored "${exe}")
  foreach(target IN ITEMS ${exe} ${exe_underscored})
    if(TARGET ${target})
      target_compile_definitions(wmr-hil PRIVATE
        WMR_LAUNCHER_${macro}_EXE="$<TARGET_FILE:${target}>")
      break()
    endif()
  endforeach()
endforeach()

if(BUILD_TESTING)
  wmr_add_gtest(wmr_launcher_session_test LABEL unit
    SOURCES test/session_test.cpp
    LIBS wmr::launcher_core)
  target_compile_definitions(wmr_launcher_session_test PRIVATE
    WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The plan from the shipped sessions/*.yaml, the supervisor with a manual clock and fake
  # children, the report from fixed inputs: no process is started, no participant created.
  wmr_add_gtest(wmr_launcher_plan_test LABEL unit
    SOURCES test/plan_test.cpp
    LIBS wmr::launcher_core)
  target_compile_definitions(wmr_launcher_plan_test PRIVATE
    WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  wmr_add_gtest(wmr_launcher_supervisor_test LABEL unit
    SOURCES test/supervisor_test.cpp
    LIBS wmr::launcher_core)
  target_compile_definitions(wmr_launcher_supervisor_test PRIVATE
    WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  wmr_add_gtest(wmr_launcher_report_test LABEL unit
    SOURCES test/report_test.cpp
    LIBS wmr::launcher nlohmann_json::nlohmann_json)
  target_compile_definitions(wmr_launcher_report_test PRIVATE
    WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # A stand-in for wmr-plant / wmr-controller (its role from its file name): sleeps, exits with
  # a given code, ignores SIGTERM, or publishes made-up ground truth / controller state.
  add_executable(wmr_launcher_stand_in test/stand_in.cpp)
  target_link_libraries(wmr_launcher_stand_in PRIVATE wmr::dds nlohmann_json::nlohmann_json
                        wmr::build_options)
  wmr_add_gtest(wmr_launcher_supervision_test LABEL integration
    SOURCES test/supervision_test.cpp
    LIBS nlohmann_json::nlohmann_json)
  add_dependencies(wmr_launcher_supervision_test wmr-hil wmr_launcher_stand_in)
  target_compile_definitions(wmr_launcher_supervision_test PRIVATE
    WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WMR_HIL_EXE="$<TARGET_FILE:wmr-hil>"
    WMR_STAND_IN_EXE="$<TARGET_FILE:wmr_launcher_stand_in>")
endif()

# The session reader under libFuzzer (scripts/fuzz.sh) and its corpus replayed as a unit test
# (cmake/Fuzz.cmake; fuzz/README.md). Every shipped session must be accepted.
wmr_add_fuzz_target(NAME session SOURCE fuzz/session_fuzz.cpp
  LIBS wmr::launcher_core wmr::scenario
  ACCEPT ${PROJECT_SOURCE_DIR}/sessions
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus
  OPTIONS -max_len=8192 -dict=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/session.dict
  DEFINITIONS WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
