# The recorder's benchmark helper (bench/recorder_bench.sh runs it; it prints figures, not a test):
# a SensorSample flooding publisher, a bare subscriber (the DDS baseline) and the no-DDS
# disk-write baseline. recorder/BENCHMARK.md.
if(NOT TARGET wmr::recorder_io)
  return()
endif()
add_executable(wmr_recorder_flood flood.cpp)
target_link_libraries(wmr_recorder_flood PRIVATE wmr::recorder_io wmr::app CLI11::CLI11
                      wmr::build_options)
