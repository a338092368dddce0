# The plant's truth as a DDS sample: links the IDL types, creates no participant.
add_library(wmr_plant_codec src/truth_codec.cpp)
add_library(wmr::plant_codec ALIAS wmr_plant_codec)
target_include_directories(wmr_plant_codec PUBLIC include)
target_link_libraries(wmr_plant_codec PUBLIC wmr::plant_core wmr::idl PRIVATE wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_plant_codec_test SOURCES test/truth_codec_test.cpp LIBS wmr::plant_codec)
endif()
