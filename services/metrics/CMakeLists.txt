# The sample table of a run and its summary: pure, streams only.
add_library(wmr_metrics src/latency_histogram.cpp src/percentile.cpp src/samples.cpp
                        src/shortest_double.cpp src/summary.cpp)
add_library(wmr::metrics ALIAS wmr_metrics)
target_include_directories(wmr_metrics PUBLIC include)
target_link_libraries(wmr_metrics PUBLIC nlohmann_json::nlohmann_json PRIVATE wmr::build_options)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_metrics_test SOURCES test/metrics_test.cpp LIBS wmr::metrics)
endif()
