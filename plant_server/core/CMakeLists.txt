add_library(wmr_plant_core src/plant.cpp src/plant_simulator.cpp)
add_library(wmr::plant_core ALIAS wmr_plant_core)
target_include_directories(wmr_plant_core PUBLIC include)
target_link_libraries(wmr_plant_core PUBLIC wmr::model PRIVATE wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_plant_core_test SOURCES test/plant_test.cpp LIBS wmr::plant_core)
endif()
