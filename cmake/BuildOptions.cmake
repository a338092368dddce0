# Project-wide compile options travel through one interface target, never through global flags.
# Every wmr-hil target links wmr::build_options PRIVATE.
add_library(wmr_build_options INTERFACE)
add_library(wmr::build_options ALIAS wmr_build_options)
target_compile_features(wmr_build_options INTERFACE cxx_std_20)
target_compile_options(wmr_build_options INTERFACE
  $<$<COMPILE_LANGUAGE:CXX,C>:-Wall -Wextra -Wpedantic>
  $<$<BOOL:${WMR_WERROR}>:-Werror>)

# float-cast-overflow (a double outside the target integer's range converted to it) is part of
# clang's -fsanitize=undefined but not of GCC's, which this tree is built with; named here so the
# fuzz corpus replays catch what the clang fuzz build catches.
if(WMR_SANITIZE)
  target_compile_options(wmr_build_options INTERFACE
    -fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  target_link_options(wmr_build_options INTERFACE -fsanitize=address,undefined,float-cast-overflow)
endif()

# Every executable a `-L unit` test run needs. The sanitizer tree builds just this target
# (`cmake --build build-asan --target wmr_unit_tests`): the processes and the benchmarks are
# built and exercised by the release tree, and compiling them twice was a third of CI's time.
if(NOT TARGET wmr_unit_tests)
  add_custom_target(wmr_unit_tests)
endif()

# Register a GoogleTest executable with CTest. LABEL is unit (pure libraries, run under the
# sanitizers too) or integration (starts processes, loopback DDS).
function(wmr_add_gtest name)
  cmake_parse_arguments(arg "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT arg_LABEL)
    set(arg_LABEL unit)
  endif()
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest GTest::gtest_main
                                        wmr::build_options)
  # TIMEOUT: a hang fails the test; no test asserts an upper bound on wall time itself.
  gtest_discover_tests(${name} PROPERTIES LABELS ${arg_LABEL} TIMEOUT 300 DISCOVERY_TIMEOUT 60)
  if(arg_LABEL STREQUAL "unit")
    add_dependencies(wmr_unit_tests ${name})
  endif()
endfunction()
