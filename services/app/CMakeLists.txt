# What every process shell shares: logging, the stop signal, the exit codes (exit_code.hpp), child
# processes (child_process.hpp) and the checks of numeric options (cli_checks.hpp). No DDS.
find_package(Threads REQUIRED)
add_library(wmr_app src/child_process.cpp src/cli_checks.cpp src/log.cpp src/process_cpu.cpp
  src/stop_signal.cpp)
add_library(wmr::app ALIAS wmr_app)
target_include_directories(wmr_app PUBLIC include)
target_link_libraries(wmr_app PUBLIC Threads::Threads CLI11::CLI11 PRIVATE wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_app_test SOURCES test/app_test.cpp LIBS wmr::app)
  wmr_add_gtest(wmr_app_child_process_test SOURCES test/child_process_test.cpp LIBS wmr::app)
endif()
