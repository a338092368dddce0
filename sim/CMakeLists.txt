# The in-process runner wmr-sim (plant + controller with no DDS) and the paper's verdict. The
# scenario it runs is scenario/'s.
find_package(Threads REQUIRED)
add_library(wmr_sim src/run.cpp src/sweep.cpp src/verdict.cpp)
add_library(wmr::sim ALIAS wmr_sim)
target_include_directories(wmr_sim PUBLIC include)
target_link_libraries(wmr_sim PUBLIC wmr::scenario wmr::scoring wmr::metrics
                      PRIVATE wmr::loop wmr::build_options)

add_executable(wmr-sim src/main.cpp)
target_link_libraries(wmr-sim PRIVATE wmr::sim wmr::app CLI11::CLI11 Threads::Threads
                      wmr::build_options)

# wmr-sweep: a scenario over a grid or random sample of parameters, on all cores.
target_link_libraries(wmr_sim PRIVATE Threads::Threads)
add_executable(wmr-sweep src/sweep_main.cpp)
target_link_libraries(wmr-sweep PRIVATE wmr::sim wmr::app CLI11::CLI11 wmr::build_options)
target_compile_definitions(wmr-sweep PRIVATE
  WMR_SWEEP_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/plot_sweep.gp")

add_executable(wmr-verdict src/verdict_main.cpp)
target_link_libraries(wmr-verdict PRIVATE wmr::sim wmr::app CLI11::CLI11 wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_sim_test SOURCES test/scenario_test.cpp LIBS wmr::sim)
  target_compile_definitions(wmr_sim_test PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  wmr_add_gtest(wmr_sim_sweep_test SOURCES test/sweep_test.cpp LIBS wmr::sim)
  target_compile_definitions(wmr_sim_sweep_test PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(BUILD_TESTING)
  add_test(NAME wmr_sim_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.sh
                                    $<TARGET_FILE:wmr-sim> ${PROJECT_SOURCE_DIR})
  set_tests_properties(wmr_sim_cli PROPERTIES LABELS integration)
endif()

if(BUILD_TESTING)
  # Every row of a small sweep against a separate wmr-sim process; 1 thread against 2.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME wmr_sim_sweep_cli
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/sweep_cli_test.py
                   $<TARGET_FILE:wmr-sweep> $<TARGET_FILE:wmr-sim> ${PROJECT_SOURCE_DIR})
  set_tests_properties(wmr_sim_sweep_cli PROPERTIES LABELS integration TIMEOUT 300)
endif()
