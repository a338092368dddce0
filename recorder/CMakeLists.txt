# The recorder component: the MCAP file format library (pure, no DDS) and the recorder, export,
# plot and replay tools that feed it from DDS and read it back. recorder/README.md.
add_subdirectory(mcap)
if(NOT WMR_BUILD_DDS)
  return()
endif()

# The schema of every channel is the real IDL the types are compiled from, embedded at build time.
set(wmr_recorder_idl ${PROJECT_SOURCE_DIR}/idl/wmr.idl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${wmr_recorder_idl})
file(READ ${wmr_recorder_idl} WMR_IDL_TEXT)
configure_file(src/schema_idl.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/schema_idl.hpp @ONLY)

# Pure: topic filters, the queue, seq gaps, the snapshot window, the control rules (no DDS, no
# IDL).
add_library(wmr_recorder_core
  include/wmr/recorder/bounded_queue.hpp
  include/wmr/recorder/recorder_control.hpp
  include/wmr/recorder/seq_tracker.hpp
  include/wmr/recorder/snapshot_window.hpp
  include/wmr/recorder/topic_filter.hpp
  src/recorder_control.cpp
  src/seq_tracker.cpp
  src/topic_filter.cpp)
add_library(wmr::recorder_core ALIAS wmr_recorder_core)
target_include_directories(wmr_recorder_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
find_package(Threads REQUIRED)
target_link_libraries(wmr_recorder_core PUBLIC Threads::Threads PRIVATE wmr::build_options)

# Translation between samples and recordings: CDR payloads, fields, reading files back, the
# swap-mode comparison, comparing two recordings. Links the IDL types and the MCAP library;
# creates no participant.
add_library(wmr_recorder_io
  include/wmr/recorder/command_compare.hpp
  include/wmr/recorder/messages.hpp
  include/wmr/recorder/recording.hpp
  include/wmr/recorder/recording_compare.hpp
  src/command_compare.cpp
  src/messages.cpp
  src/recording.cpp
  src/recording_compare.cpp)
add_library(wmr::recorder_io ALIAS wmr_recorder_io)
target_include_directories(wmr_recorder_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wmr_recorder_io PUBLIC wmr::recorder_core wmr::mcap wmr::dds
                      wmr::sample_join nlohmann_json::nlohmann_json
                      PRIVATE wmr::build_options)

add_executable(wmr-record src/record_main.cpp)
target_include_directories(wmr-record PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(wmr-record PRIVATE wmr::recorder_io wmr::app wmr::build_options)

add_executable(wmr-export src/export_main.cpp)
target_link_libraries(wmr-export PRIVATE wmr::recorder_io wmr::scenario wmr::scoring CLI11::CLI11
                      wmr::build_options)

add_executable(wmr-plot src/plot_main.cpp)
target_link_libraries(wmr-plot PRIVATE wmr::recorder_io wmr::app CLI11::CLI11 wmr::build_options)
target_compile_definitions(wmr-plot PRIVATE
  WMR_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/plot_samples.gp")

add_executable(wmr-replay src/replay_main.cpp)
target_link_libraries(wmr-replay PRIVATE wmr::recorder_io wmr::parameter_codec wmr::app
                                         wmr::build_options)

# Reading a recording under libFuzzer (scripts/fuzz.sh) and its corpus replayed as a unit test
# (cmake/Fuzz.cmake; fuzz/README.md): the MCAP reader and what the tools do with an opened file.
wmr_add_fuzz_target(NAME recording SOURCE fuzz/recording_fuzz.cpp
  LIBS wmr::recorder_io wmr::metrics
  ACCEPT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/valid
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/damaged
  OPTIONS -max_len=16384 -malloc_limit_mb=256 -dict=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/mcap.dict)

if(BUILD_TESTING)
  # Writes fuzz/corpus/ (fuzz/README.md): recordings made by our own writer, and damaged copies.
  add_executable(wmr_recording_fuzz_seeds fuzz/make_seeds.cpp)
  target_link_libraries(wmr_recording_fuzz_seeds PRIVATE wmr::recorder_io wmr::build_options)

  wmr_add_gtest(wmr_recorder_test LABEL unit
    SOURCES test/recorder_test.cpp
    LIBS wmr::recorder_io)

  # The recorder's real-time reader profiles in every shipped profiles file (one process each).
  add_executable(wmr_recorder_profiles_test test/recorder_profiles_test.cpp)
  target_link_libraries(wmr_recorder_profiles_test PRIVATE fastrtps wmr::build_options)
  add_dependencies(wmr_unit_tests wmr_recorder_profiles_test)  # labelled unit: built for -L unit
  if(WMR_SANITIZE)
    # Comparing ReaderQos whole reaches SerializedPayload_t::operator== (a Fast DDS 2.9 header),
    # which calls memcmp(nullptr, nullptr, 0) for empty user data: UBSan's nonnull-attribute
    # check fires in Fast DDS's inline code, not ours. Only that check is off, for this file (a
    # source's options come after the sanitizer flags of wmr::build_options; a target's before).
    set_source_files_properties(test/recorder_profiles_test.cpp PROPERTIES COMPILE_OPTIONS
                                -fno-sanitize=nonnull-attribute)
  endif()
  foreach(file IN ITEMS loopback shm datasharing)
    add_test(NAME recorder_profiles_${file}
             COMMAND wmr_recorder_profiles_test ${PROJECT_SOURCE_DIR}/config/dds/${file}.xml)
    set_tests_properties(recorder_profiles_${file} PROPERTIES LABELS unit)
  endforeach()

  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(wmr_recorder_it_dir ${PROJECT_SOURCE_DIR}/tests/recorder)
  foreach(script IN ITEMS record_sigkill bad_input record_lockstep export_matches_sim
                         swap_controller replay_roundtrip options_exercised snapshot_fault
                         pause_split)
    add_test(NAME it_recorder_${script}
             COMMAND ${Python3_EXECUTABLE} ${wmr_recorder_it_dir}/${script}.py)
    set_tests_properties(it_recorder_${script} PROPERTIES LABELS integration TIMEOUT 90
                         ENVIRONMENT "WMR_BUILD_DIR=${PROJECT_BINARY_DIR}")
  endforeach()
  set_tests_properties(it_recorder_record_sigkill it_recorder_record_lockstep
                       it_recorder_replay_roundtrip it_recorder_options_exercised
                       it_recorder_snapshot_fault it_recorder_pause_split
                       PROPERTIES FIXTURES_REQUIRED mcap_js)
  # Real-time sessions driven from outside (wmr-hil recorder, signals, a killed controller).
  set_property(TEST it_recorder_snapshot_fault it_recorder_pause_split APPEND PROPERTY LABELS
               realtime)
  # A real-time session killed mid-run (scripts/test.sh may rerun it once, by name).
  set_property(TEST it_recorder_record_sigkill APPEND PROPERTY LABELS realtime)
endif()
