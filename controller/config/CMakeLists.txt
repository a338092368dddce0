add_library(wmr_controller_config src/controller_config.cpp src/parameter_change.cpp)
add_library(wmr::controller_config ALIAS wmr_controller_config)
target_include_directories(wmr_controller_config PUBLIC include)
target_link_libraries(wmr_controller_config PUBLIC wmr::controller_core wmr::config
                      PRIVATE wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_parameter_change_test SOURCES test/parameter_change_test.cpp
                LIBS wmr::controller_config)
endif()
