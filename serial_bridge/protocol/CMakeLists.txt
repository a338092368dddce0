# The board link protocol, specified in ../PROTOCOL.md.

# The board half: plain C99, what the PIC16F877 firmware compiles. No heap, no floats.
add_library(wmr_link_c STATIC c/wmr_link.c)
add_library(wmr::link_c ALIAS wmr_link_c)
target_include_directories(wmr_link_c PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/c)
set_target_properties(wmr_link_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                            C_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
# Implicit narrowing is where 8-bit code goes wrong: make every one visible.
target_compile_options(wmr_link_c PRIVATE -Wconversion -Wsign-conversion)
target_link_libraries(wmr_link_c PRIVATE wmr::build_options)

# Evidence for the board constraints: the same source compiles as freestanding code with no
# floating-point registers (any float or double would fail to compile here).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  add_library(wmr_link_c_board_check OBJECT c/wmr_link.c)
  set_target_properties(wmr_link_c_board_check PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                          C_EXTENSIONS OFF)
  target_compile_options(wmr_link_c_board_check PRIVATE -ffreestanding -mgeneral-regs-only
                                                        -Wconversion -Wsign-conversion)
  target_link_libraries(wmr_link_c_board_check PRIVATE wmr::build_options)
endif()

# The host half: SI messages, fixed-point conversion, the stream decoder.
add_library(wmr_serial_protocol STATIC src/codec.cpp src/stream_decoder.cpp src/link_quality.cpp)
add_library(wmr::serial_protocol ALIAS wmr_serial_protocol)
target_include_directories(wmr_serial_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(wmr_serial_protocol PUBLIC cxx_std_20)
set_target_properties(wmr_serial_protocol PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(wmr_serial_protocol PUBLIC wmr::link_c PRIVATE wmr::build_options)

# The link decoder under libFuzzer (scripts/fuzz.sh) and its corpus replayed as a unit test
# (cmake/Fuzz.cmake; fuzz/README.md).
wmr_add_fuzz_target(NAME serial_decoder SOURCE fuzz/decoder_fuzz.cpp
  LIBS wmr::serial_protocol
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus
  OPTIONS -max_len=512)

if(BUILD_TESTING)
  # The board half alone, driven from C++ byte by byte.
  wmr_add_gtest(wmr_serial_link_c_test LABEL unit
    SOURCES test/crc_cobs_test.cpp test/link_c_test.cpp
    LIBS wmr::link_c)
  wmr_add_gtest(wmr_serial_protocol_test LABEL unit
    SOURCES test/codec_test.cpp test/stream_decoder_test.cpp test/link_quality_test.cpp
            test/param_frames_test.cpp
    LIBS wmr::serial_protocol)
endif()
