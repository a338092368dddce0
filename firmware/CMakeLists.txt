# Firmware in the loop (issue 16): the main board's controller as PIC16F877 machine code (gpasm),
# run in gpsim behind a pseudo-terminal by the module wmr_link (gpsim/). README.md says how.

# The line at bit level and the wall-clock pacer: pure, tested without gpsim.
add_library(wmr_uart_line STATIC gpsim/uart_line.cpp)
add_library(wmr::uart_line ALIAS wmr_uart_line)
target_include_directories(wmr_uart_line PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/gpsim)
target_compile_features(wmr_uart_line PUBLIC cxx_std_20)
set_target_properties(wmr_uart_line PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(wmr_uart_line PRIVATE wmr::build_options)

# The firmware's constant table from a scenario: the same LawParamsFor as wmr-board-sim, written
# as gpasm equates (the build's generated include; nothing generated is committed).
add_library(wmr_firmware_constants STATIC src/constants.cpp)
add_library(wmr::firmware_constants ALIAS wmr_firmware_constants)
target_include_directories(wmr_firmware_constants PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(wmr_firmware_constants PUBLIC cxx_std_20)
target_link_libraries(wmr_firmware_constants PUBLIC wmr::board_c PRIVATE wmr::build_options)
add_executable(wmr-firmware-constants src/constants_main.cpp)
target_link_libraries(wmr-firmware-constants PRIVATE wmr::firmware_constants wmr::board_constants
                                                     wmr::scenario wmr::app CLI11::CLI11
                                                     wmr::build_options)

# The process the launcher's serial-gpsim kind starts: checks the firmware's constants against the
# session's scenario and becomes gpsim (src/board_gpsim_main.cpp).
add_executable(wmr-board-gpsim src/board_gpsim_main.cpp)
target_compile_definitions(wmr-board-gpsim PRIVATE WMR_FIRMWARE_DIR="${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(wmr-board-gpsim PRIVATE wmr::firmware_constants wmr::board_constants
                                              wmr::scenario wmr::app CLI11::CLI11
                                              wmr::build_options)

find_program(WMR_GPASM gpasm)
find_library(WMR_GPSIM_LIBRARY gpsim)
find_path(WMR_GPSIM_INCLUDE gpsim/modules.h)
find_program(WMR_GPSIM gpsim)
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(WMR_GLIB IMPORTED_TARGET glib-2.0)
endif()

set(WMR_FIRMWARE_SCENARIO ${PROJECT_SOURCE_DIR}/scenarios/paper-controllable-sat-potentiometer.yaml
    CACHE FILEPATH "The scenario whose controller constants the firmware build bakes in")

# The line rate: the USART's SPBRG with BRGH = 1 (baud = 20 MHz / (16 (SPBRG + 1)): 4 gives
# 250 000 baud, 10 the 113 636 of the first firmware), assembled into the firmware and, as the
# bit time in instruction cycles (4 (SPBRG + 1)), compiled into the gpsim module's default.
set(WMR_FIRMWARE_SPBRG 4 CACHE STRING "The firmware's USART SPBRG (BRGH = 1, 20 MHz)")
if(NOT WMR_FIRMWARE_SPBRG MATCHES "^[0-9]+$" OR WMR_FIRMWARE_SPBRG GREATER 255)
  message(FATAL_ERROR "WMR_FIRMWARE_SPBRG must be 0..255, not '${WMR_FIRMWARE_SPBRG}'")
endif()
math(EXPR WMR_FIRMWARE_CYCLES_PER_BIT "4 * (${WMR_FIRMWARE_SPBRG} + 1)")

if(NOT WMR_GPASM)
  message(STATUS "firmware: gpasm not found (apt-get install gputils): the PIC firmware is not "
                 "built and its tests are skipped")
else()
  set(fw ${CMAKE_CURRENT_BINARY_DIR}/wmr_board_fw)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/law_constants.inc ${CMAKE_CURRENT_BINARY_DIR}/trig_table.inc
    COMMAND wmr-firmware-constants --scenario ${WMR_FIRMWARE_SCENARIO}
            --out ${CMAKE_CURRENT_BINARY_DIR}/law_constants.inc
            --trig-out ${CMAKE_CURRENT_BINARY_DIR}/trig_table.inc --trig-org 0x1400
    DEPENDS wmr-firmware-constants ${WMR_FIRMWARE_SCENARIO}
    COMMENT "firmware: the law's constant table from ${WMR_FIRMWARE_SCENARIO}")
  set(asm_sources src/wmr_board.asm src/q24.inc src/link.inc src/law.inc)
  list(TRANSFORM asm_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  # gpasm: default radix hex, so every source says `list r=dec`; -w 1: messages off (bank
  # reminders), warnings kept; a warning or error fails the build (gpasm exits non-zero).
  add_custom_command(
    OUTPUT ${fw}.hex ${fw}.cod ${fw}.lst
    COMMAND ${WMR_GPASM} -w 1 -D SPBRG_VALUE=${WMR_FIRMWARE_SPBRG} -I ${CMAKE_CURRENT_SOURCE_DIR}/src
            -I ${CMAKE_CURRENT_BINARY_DIR} -o ${fw}.hex ${CMAKE_CURRENT_SOURCE_DIR}/src/wmr_board.asm
    DEPENDS ${asm_sources} ${CMAKE_CURRENT_BINARY_DIR}/law_constants.inc
            ${CMAKE_CURRENT_BINARY_DIR}/trig_table.inc
    COMMENT "firmware: gpasm wmr_board.asm (PIC16F877)")
  add_custom_target(wmr_firmware ALL DEPENDS ${fw}.hex ${fw}.cod)
endif()

if(NOT WMR_GPSIM_LIBRARY OR NOT WMR_GPSIM_INCLUDE OR NOT WMR_GLIB_FOUND)
  message(STATUS "firmware: gpsim-dev or glib-2.0 not found (apt-get install gpsim gpsim-dev "
                 "libglib2.0-dev pkg-config): the gpsim module wmr_link is not built")
else()
  # The gpsim module: loaded by gpsim (`module library .../libwmr_gpsim_link.so`).
  add_library(wmr_gpsim_link MODULE gpsim/wmr_gpsim_link.cpp
                                    ${PROJECT_SOURCE_DIR}/serial_bridge/emulator/pty.cpp)
  target_include_directories(wmr_gpsim_link PRIVATE ${PROJECT_SOURCE_DIR}/serial_bridge/emulator)
  target_include_directories(wmr_gpsim_link SYSTEM PRIVATE ${WMR_GPSIM_INCLUDE})
  target_compile_definitions(wmr_gpsim_link
                             PRIVATE WMR_FIRMWARE_CYCLES_PER_BIT=${WMR_FIRMWARE_CYCLES_PER_BIT})
  target_link_libraries(wmr_gpsim_link PRIVATE wmr::uart_line ${WMR_GPSIM_LIBRARY} PkgConfig::WMR_GLIB
                                               wmr::build_options)
endif()

if(TARGET wmr_firmware AND TARGET wmr_gpsim_link)
  # The gpsim script with this build's paths (the launcher's serial-gpsim kind runs it).
  set(WMR_FIRMWARE_HEX ${fw}.hex)
  configure_file(gpsim/wmr_board.stc.in ${CMAKE_CURRENT_BINARY_DIR}/wmr_board.stc.gen @ONLY)
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/wmr_board.stc
       INPUT ${CMAKE_CURRENT_BINARY_DIR}/wmr_board.stc.gen)
endif()

if(BUILD_TESTING)
  # The C board core's law on the firmware test's inputs (the expected values).
  add_executable(wmr-firmware-law-reference test/law_reference.cpp)
  target_link_libraries(wmr-firmware-law-reference PRIVATE wmr::board_constants wmr::scenario
                                                           CLI11::CLI11 wmr::build_options)
  wmr_add_gtest(wmr_uart_line_test LABEL unit
    SOURCES test/uart_line_test.cpp
    LIBS wmr::uart_line)

  # The firmware in gpsim (tests/firmware/): skipped (77) where gpsim or the firmware is missing,
  # failed instead under WMR_NO_SKIP=1.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME it_firmware_law_table
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/firmware/law_table.py)
  # Deterministic results (no realtime label: never rerun); gpsim paced to the wall clock.
  set_tests_properties(it_firmware_law_table PROPERTIES LABELS "integration" TIMEOUT 120
                       SKIP_RETURN_CODE 77 ENVIRONMENT "WMR_BUILD_DIR=${PROJECT_BINARY_DIR}")
  # The link and the session against the test's own host: 10 ms input, a 50 ms watchdog (a host
  # stall can trip it: realtime, scripts/test.sh may rerun once).
  add_test(NAME it_firmware_link_session
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/firmware/link_session.py)
  set_tests_properties(it_firmware_link_session PROPERTIES LABELS "integration;realtime"
                       TIMEOUT 120 SKIP_RETURN_CODE 77
                       ENVIRONMENT "WMR_BUILD_DIR=${PROJECT_BINARY_DIR}")
  if(WMR_BUILD_DDS)
    # Two 15 s real-time HIL sessions (emulated board, firmware in gpsim) compared (domains 225,
    # 226) and the bridge / gpsim restarts (domain 227).
    foreach(name hil_session_gpsim restarts)
      add_test(NAME it_firmware_${name}
               COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/firmware/${name}.py)
      set_tests_properties(it_firmware_${name} PROPERTIES LABELS "integration;realtime"
                           TIMEOUT 180 SKIP_RETURN_CODE 77
                           ENVIRONMENT "WMR_BUILD_DIR=${PROJECT_BINARY_DIR}")
    endforeach()
  endif()
endif()
