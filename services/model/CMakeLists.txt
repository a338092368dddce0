# The robot model: pure math on Eigen, no I/O.
add_library(wmr_model
  src/command.cpp
  src/disturbance.cpp
  src/geometry.cpp
  src/path.cpp
  src/robot.cpp
  src/sensor.cpp
  src/torch.cpp
  src/validate.cpp)
add_library(wmr::model ALIAS wmr_model)
target_include_directories(wmr_model PUBLIC include)
target_link_libraries(wmr_model PUBLIC Eigen3::Eigen PRIVATE wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_model_test
    SOURCES test/robot_test.cpp test/geometry_test.cpp test/path_test.cpp test/sensor_test.cpp
            test/disturbance_test.cpp
    LIBS wmr::model)
endif()
