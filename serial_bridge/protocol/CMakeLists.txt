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

if(BUILD_TESTING)
  # The board half alone, driven from C++ byte by byte.
  wmr_add_gtest(wmr_serial_link_c_test LABEL unit
    SOURCES test/crc_cobs_test.cpp test/link_c_test.cpp
    LIBS wmr::link_c)
endif()
