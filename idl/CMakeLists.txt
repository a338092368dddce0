# The message types of the DDS processes: idl/wmr.idl compiled by fastddsgen at build time into the
# build tree (nothing generated is committed). Consumers include "wmr/msg/wmrPubSubTypes.h" (types
# and their TopicDataTypes) and "wmr/msg/topics.hpp" (topic names and profile names).
if(NOT WMR_BUILD_DDS)
  return()
endif()

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(WMR_FASTDDSGEN fastddsgen REQUIRED)

set(wmr_idl_file ${CMAKE_CURRENT_SOURCE_DIR}/wmr.idl)
set(wmr_idl_gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(wmr_idl_gen_dir ${wmr_idl_gen_root}/wmr/msg)
set(wmr_idl_outputs
    ${wmr_idl_gen_dir}/wmr.h
    ${wmr_idl_gen_dir}/wmr.cxx
    ${wmr_idl_gen_dir}/wmrPubSubTypes.h
    ${wmr_idl_gen_dir}/wmrPubSubTypes.cxx)

add_custom_command(
  OUTPUT ${wmr_idl_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${wmr_idl_gen_dir}
  COMMAND ${WMR_FASTDDSGEN} -replace -d ${wmr_idl_gen_dir} ${wmr_idl_file}
  DEPENDS ${wmr_idl_file}
  COMMENT "fastddsgen: generating the wmr::msg types from idl/wmr.idl"
  VERBATIM)

add_library(wmr_idl
  ${wmr_idl_gen_dir}/wmr.cxx
  ${wmr_idl_gen_dir}/wmrPubSubTypes.cxx
  include/wmr/msg/topics.hpp)
add_library(wmr::idl ALIAS wmr_idl)
target_include_directories(wmr_idl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${wmr_idl_gen_root}>)
target_link_libraries(wmr_idl PUBLIC fastcdr fastrtps PRIVATE wmr::build_options)
# The code fastddsgen 2.3.0 generates compiles warning-free with -Wall -Wextra -Wpedantic today;
# should a later generator not, relax warnings here, on this target only.
set_target_properties(wmr_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(BUILD_TESTING)
  # Sample makers and bit-exact comparisons, shared with the tests of services/dds.
  add_library(wmr_idl_test_samples INTERFACE)
  add_library(wmr::idl_test_samples ALIAS wmr_idl_test_samples)
  target_include_directories(wmr_idl_test_samples INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_link_libraries(wmr_idl_test_samples INTERFACE wmr::idl GTest::gtest)

  wmr_add_gtest(wmr_idl_test LABEL unit
    SOURCES test/idl_test.cpp test/samples.hpp
    LIBS wmr::idl wmr::idl_test_samples)
endif()
