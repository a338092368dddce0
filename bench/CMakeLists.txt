# Benchmarks print figures; they are not tests. Run: build/bench/wmr_core_bench
add_executable(wmr_core_bench core_bench.cpp)
target_link_libraries(wmr_core_bench PRIVATE wmr::sim wmr::scenario benchmark::benchmark wmr::build_options)
target_compile_definitions(wmr_core_bench PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(WMR_BUILD_DDS)
  # CDR of every topic type (generated PubSubTypes) and the serial board-link frame codec.
  add_executable(wmr_codec_bench codec_bench.cpp)
  target_link_libraries(wmr_codec_bench PRIVATE wmr::idl wmr::serial_protocol benchmark::benchmark
                        wmr::build_options)

  add_executable(wmr_dds_pingpong dds_pingpong.cpp)
  target_link_libraries(wmr_dds_pingpong PRIVATE wmr::idl wmr::metrics wmr::build_options)
endif()
add_subdirectory(recorder_bench)  # wmr_recorder_flood: bench/recorder_bench.sh
