cmake_minimum_required(VERSION 3.25)
project(wmr_hil VERSION 0.1.0 DESCRIPTION "Software- and hardware-in-the-loop runs of a welding mobile robot over DDS"
        LANGUAGES C CXX)

option(WMR_WERROR "Treat warnings as errors" OFF)
option(WMR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WMR_BUILD_DDS "Build the DDS processes (needs Fast DDS, Fast-CDR, fastddsgen)" ON)
option(WMR_BUILD_BENCHMARKS "Build the benchmarks (needs Google Benchmark)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(CTest)
include(cmake/BuildOptions.cmake)
include(cmake/Fuzz.cmake)
# Ask CMake for its code model (file API), so tools/check_layers.py can read the link graph.
file(WRITE ${CMAKE_BINARY_DIR}/.cmake/api/v1/query/codemodel-v2 "")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(WMR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# The tree is the dependency graph: services (model, config, metrics) <- plant_server, controller
# cores <- scenario <- sim; idl <- services/dds <- the DDS processes (tools/check_layers.py).
set(WMR_COMPONENTS "services;plant_server;controller;idl;scenario;sim;serial_bridge;firmware;recorder;launcher;latency;tests"
    CACHE STRING "Top-level components to build (a subset builds faster while working on one)")
foreach(component IN LISTS WMR_COMPONENTS)
  add_subdirectory(${component})
endforeach()
if(WMR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(BUILD_TESTING)
  # No library depends on one above it (README.md, "Layers").
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME layers COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_layers.py
                               ${PROJECT_BINARY_DIR})
  set_tests_properties(layers PROPERTIES LABELS unit)
  # config/dds/loopback-fleet.xml is loopback.xml plus socket buffers, nothing else.
  add_test(NAME fleet_profile COMMAND ${Python3_EXECUTABLE}
                                      ${PROJECT_SOURCE_DIR}/tools/check_fleet_profile.py
                                      ${PROJECT_SOURCE_DIR})
  set_tests_properties(fleet_profile PROPERTIES LABELS unit)
endif()
