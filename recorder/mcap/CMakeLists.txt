# wmr::mcap: the MCAP container format (https://mcap.dev/spec), writer and reader over bytes.
# The core depends on zstd and lz4 only; file I/O is confined to file_io.cc.
find_package(PkgConfig REQUIRED)
pkg_check_modules(WMR_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(WMR_LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(wmr_mcap
  src/compression.cc
  src/crc32.cc
  src/doctor.cc
  src/info.cc
  src/recover.cc
  src/salvage.cc
  src/serialization.cc
  src/file_io.cc
  src/memory_sink.cc
  src/reader.cc
  src/writer.cc)
add_library(wmr::mcap ALIAS wmr_mcap)
target_include_directories(wmr_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(wmr_mcap PUBLIC cxx_std_20)
target_link_libraries(wmr_mcap PRIVATE PkgConfig::WMR_ZSTD PkgConfig::WMR_LZ4 wmr::build_options)

# wmr-mcap doctor | recover | info: a thin shell over Diagnose, Recover and Inspect (no DDS).
add_executable(wmr-mcap tool/wmr_mcap_main.cc)
target_link_libraries(wmr-mcap PRIVATE wmr::mcap wmr::app CLI11::CLI11
                      nlohmann_json::nlohmann_json wmr::build_options)

# doctor, recover and info under libFuzzer (scripts/fuzz.sh mcap_repair) and their corpus replay
# (unit test mcap_repair_fuzz_corpus_replay), on the recording target's seeds.
set(wmr_recording_corpus ${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/corpus)
wmr_add_fuzz_target(NAME mcap_repair SOURCE fuzz/repair_fuzz.cc
  LIBS wmr::mcap
  ACCEPT ${wmr_recording_corpus}/valid
  CORPUS ${wmr_recording_corpus}/damaged
  OPTIONS -max_len=16384 -malloc_limit_mb=256 -dict=${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/mcap.dict)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
