# DDS sample <-> core type translation: links the IDL types, creates no participant.
if(NOT WMR_BUILD_DDS)
  return()
endif()
add_library(wmr_codec src/codec.cpp src/health.cpp)
add_library(wmr::codec ALIAS wmr_codec)
target_include_directories(wmr_codec PUBLIC include)
target_link_libraries(wmr_codec PUBLIC wmr::idl wmr::model PRIVATE wmr::build_options)

# The live parameter topics (issue 15) <-> controller/config's changes.
add_library(wmr_parameter_codec src/parameter.cpp)
add_library(wmr::parameter_codec ALIAS wmr_parameter_codec)
target_include_directories(wmr_parameter_codec PUBLIC include)
target_link_libraries(wmr_parameter_codec PUBLIC wmr::idl wmr::controller_config
                      PRIVATE wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_codec_test SOURCES test/codec_test.cpp LIBS wmr::codec)
  wmr_add_gtest(wmr_parameter_codec_test SOURCES test/parameter_test.cpp
                LIBS wmr::parameter_codec)
endif()
