# The experiment a session runs, below every process and beside sim/ (scenario/README.md):
#   wmr::scenario     loading, overrides, validation, and each process's slice of a scenario
#   wmr::scoring      the one row builder of samples.csv and the summary's options (no DDS)
#   wmr::sample_join  wmr/ground_truth + wmr/controller_state samples joined into those rows
#                     (links the IDL types, creates no participant; DDS builds only)
add_library(wmr_scenario src/scenario.cpp src/robots_file.cpp)
add_library(wmr::scenario ALIAS wmr_scenario)
target_include_directories(wmr_scenario PUBLIC include)
target_link_libraries(wmr_scenario PUBLIC wmr::plant_config wmr::controller_config
                      PRIVATE wmr::build_options)

add_library(wmr_scoring src/rows.cpp)
add_library(wmr::scoring ALIAS wmr_scoring)
target_include_directories(wmr_scoring PUBLIC include)
target_link_libraries(wmr_scoring PUBLIC wmr::plant_core wmr::metrics PRIVATE wmr::build_options)

if(WMR_BUILD_DDS)
  add_library(wmr_sample_join src/sample_join.cpp)
  add_library(wmr::sample_join ALIAS wmr_sample_join)
  target_include_directories(wmr_sample_join PUBLIC include)
  target_link_libraries(wmr_sample_join PUBLIC wmr::scoring wmr::plant_codec wmr::idl
                        PRIVATE wmr::build_options)
endif()

if(BUILD_TESTING)
  wmr_add_gtest(wmr_scenario_test LABEL unit SOURCES test/scenario_test.cpp LIBS wmr::scenario)
  target_compile_definitions(wmr_scenario_test PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  wmr_add_gtest(wmr_robots_file_test LABEL unit SOURCES test/robots_file_test.cpp LIBS wmr::scenario)
  if(WMR_BUILD_DDS)
    wmr_add_gtest(wmr_sample_join_test LABEL unit SOURCES test/sample_join_test.cpp
                  LIBS wmr::sample_join)
  endif()
endif()

# The scenario reader under libFuzzer (scripts/fuzz.sh) and its corpus replayed as a unit test
# (cmake/Fuzz.cmake; fuzz/README.md). Every shipped scenario must be accepted.
wmr_add_fuzz_target(NAME scenario SOURCE fuzz/scenario_fuzz.cpp
  LIBS wmr::scenario wmr::scoring
  ACCEPT ${PROJECT_SOURCE_DIR}/scenarios
  CORPUS ${PROJECT_SOURCE_DIR}/scenarios/base ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus
  OPTIONS -max_len=8192 -dict=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/scenario.dict
  DEFINITIONS WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
