add_library(wmr_controller_core src/sliding_mode.cpp)
add_library(wmr::controller_core ALIAS wmr_controller_core)
target_include_directories(wmr_controller_core PUBLIC include)
target_link_libraries(wmr_controller_core PUBLIC wmr::model PRIVATE wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_controller_core_test SOURCES test/sliding_mode_test.cpp
                LIBS wmr::controller_core wmr::plant_core)
endif()
