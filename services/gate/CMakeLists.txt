# Which wmr/command samples the robot side applies (README.md): pure, on the model's Command
# (and its counters as JSON for the stats files).
add_library(wmr_gate src/command_gate.cpp src/gate_json.cpp)
add_library(wmr::gate ALIAS wmr_gate)
target_include_directories(wmr_gate PUBLIC include)
target_link_libraries(wmr_gate PUBLIC wmr::model nlohmann_json::nlohmann_json PRIVATE wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_gate_test SOURCES test/command_gate_test.cpp LIBS wmr::gate)
endif()
