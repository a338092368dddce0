add_library(wmr_plant_config src/plant_config.cpp)
add_library(wmr::plant_config ALIAS wmr_plant_config)
target_include_directories(wmr_plant_config PUBLIC include)
target_link_libraries(wmr_plant_config PUBLIC wmr::plant_core wmr::config PRIVATE wmr::build_options)
