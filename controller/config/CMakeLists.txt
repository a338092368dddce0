add_library(wmr_controller_config src/controller_config.cpp)
add_library(wmr::controller_config ALIAS wmr_controller_config)
target_include_directories(wmr_controller_config PUBLIC include)
target_link_libraries(wmr_controller_config PUBLIC wmr::controller_core wmr::config
                      PRIVATE wmr::build_options)
