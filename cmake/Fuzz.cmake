# libFuzzer targets and their corpus replays (tools/fuzz/README.md).
#
# wmr_add_fuzz_target(NAME name SOURCE file LIBS libs... CORPUS dirs... [ACCEPT dirs...]
#                     [OPTIONS libfuzzer-flags...] [DEFINITIONS defs...])
#
# SOURCE defines the entry point with WMR_FUZZ_TARGET (tools/fuzz/fuzz_target.hpp). Two builds
# of it:
#  - WMR_FUZZ=ON (clang only; scripts/fuzz.sh configures build-fuzz/ so): the executable
#    wmr_<name>_fuzz, linked with libFuzzer, and build-fuzz/fuzz/<name>.target, which tells
#    scripts/fuzz.sh the executable, the corpus folders and the libFuzzer flags;
#  - BUILD_TESTING (any compiler): the gtest wmr_<name>_fuzz_replay, ctest
#    <name>_fuzz_corpus_replay (label unit, so also under ASan+UBSan), which feeds every file of
#    CORPUS and ACCEPT to the same entry point: it must return or throw the library's own error
#    type, and every file of an ACCEPT folder must be accepted.
option(WMR_FUZZ "Build the libFuzzer targets (needs clang; scripts/fuzz.sh)" OFF)

if(WMR_FUZZ)
  if(NOT (CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND CMAKE_C_COMPILER_ID MATCHES "Clang"))
    message(FATAL_ERROR "WMR_FUZZ: libFuzzer needs clang (compilers are ${CMAKE_C_COMPILER_ID}/"
                        "${CMAKE_CXX_COMPILER_ID}); use scripts/fuzz.sh")
  endif()
  if(WMR_SANITIZE)
    message(FATAL_ERROR "WMR_FUZZ already builds with ASan+UBSan: leave WMR_SANITIZE off")
  endif()
  # Every library a fuzz target reaches is instrumented for coverage and checked by ASan and
  # UBSan: the flags travel with wmr::build_options, which every wmr-hil target links.
  target_compile_options(wmr_build_options INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  target_link_options(wmr_build_options INTERFACE -fsanitize=address,undefined)
  add_custom_target(wmr_fuzz_targets)
endif()

set(WMR_FUZZ_HARNESS_DIR ${CMAKE_CURRENT_LIST_DIR}/../tools/fuzz)

function(wmr_add_fuzz_target)
  cmake_parse_arguments(arg "" "NAME;SOURCE" "LIBS;CORPUS;ACCEPT;OPTIONS;DEFINITIONS" ${ARGN})
  if(NOT arg_NAME OR NOT arg_SOURCE OR NOT (arg_CORPUS OR arg_ACCEPT))
    message(FATAL_ERROR "wmr_add_fuzz_target: NAME, SOURCE and CORPUS or ACCEPT are required")
  endif()
  get_filename_component(harness ${WMR_FUZZ_HARNESS_DIR} ABSOLUTE)

  if(WMR_FUZZ)
    set(exe wmr_${arg_NAME}_fuzz)
    add_executable(${exe} ${arg_SOURCE})
    target_include_directories(${exe} PRIVATE ${harness})
    target_compile_definitions(${exe} PRIVATE ${arg_DEFINITIONS})
    target_link_libraries(${exe} PRIVATE ${arg_LIBS} wmr::build_options)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    add_dependencies(wmr_fuzz_targets ${exe})
    set(lines "executable $<TARGET_FILE:${exe}>")
    foreach(dir IN LISTS arg_ACCEPT arg_CORPUS)
      string(APPEND lines "\ncorpus ${dir}")
    endforeach()
    foreach(option IN LISTS arg_OPTIONS)
      string(APPEND lines "\noption ${option}")
    endforeach()
    file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/fuzz/${arg_NAME}.target CONTENT "${lines}\n")
  endif()

  if(BUILD_TESTING)
    set(replay wmr_${arg_NAME}_fuzz_replay)
    add_executable(${replay} ${arg_SOURCE} ${harness}/replay_test.cpp)
    target_include_directories(${replay} PRIVATE ${harness})
    target_compile_definitions(${replay} PRIVATE ${arg_DEFINITIONS})
    target_link_libraries(${replay} PRIVATE ${arg_LIBS} GTest::gtest wmr::build_options)
    set(args)
    foreach(dir IN LISTS arg_CORPUS)
      list(APPEND args --corpus ${dir})
    endforeach()
    foreach(dir IN LISTS arg_ACCEPT)
      list(APPEND args --accept ${dir})
    endforeach()
    add_test(NAME ${arg_NAME}_fuzz_corpus_replay COMMAND ${replay} ${args})
    set_tests_properties(${arg_NAME}_fuzz_corpus_replay PROPERTIES LABELS unit TIMEOUT 120)
    add_dependencies(wmr_unit_tests ${replay})
  endif()
endfunction()
