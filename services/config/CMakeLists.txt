# Strict YAML configuration reading, and the readers of the model's parameters.
add_library(wmr_config src/yaml_reader.cpp src/model_config.cpp)
add_library(wmr::config ALIAS wmr_config)
target_include_directories(wmr_config PUBLIC include)
target_link_libraries(wmr_config PUBLIC wmr::model yaml-cpp PRIVATE wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_config_test SOURCES test/config_test.cpp LIBS wmr::config)
endif()
