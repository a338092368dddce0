# DDS sample <-> core type translation: links the IDL types, creates no participant.
if(NOT WMR_BUILD_DDS)
  return()
endif()
add_library(wmr_codec src/codec.cpp src/health.cpp)
add_library(wmr::codec ALIAS wmr_codec)
target_include_directories(wmr_codec PUBLIC include)
target_link_libraries(wmr_codec PUBLIC wmr::idl wmr::model PRIVATE wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_codec_test SOURCES test/codec_test.cpp LIBS wmr::codec)
endif()
