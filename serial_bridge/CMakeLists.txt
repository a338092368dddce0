# The serial bridge between wmr-hil and the robot's main board (issue 5). protocol/ is the
# board link protocol (PROTOCOL.md): a plain-C board half and a C++ host half, no I/O.
add_subdirectory(protocol)

# The board's firmware core: session state machine and the fixed-point control law. C99, no heap,
# no floats (checked below like the protocol's board half).
add_library(wmr_board_c STATIC board/wmr_board.c)
add_library(wmr::board_c ALIAS wmr_board_c)
target_include_directories(wmr_board_c PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/board)
set_target_properties(wmr_board_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                             C_EXTENSIONS OFF)
target_compile_options(wmr_board_c PRIVATE -Wconversion -Wsign-conversion)
target_link_libraries(wmr_board_c PUBLIC wmr::link_c PRIVATE wmr::build_options)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  add_library(wmr_board_c_board_check OBJECT board/wmr_board.c)
  set_target_properties(wmr_board_c_board_check PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                           C_EXTENSIONS OFF)
  target_include_directories(wmr_board_c_board_check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/board
                                                             ${CMAKE_CURRENT_SOURCE_DIR}/protocol/c)
  target_compile_options(wmr_board_c_board_check PRIVATE -ffreestanding -mgeneral-regs-only
                                                         -Wconversion -Wsign-conversion)
  target_link_libraries(wmr_board_c_board_check PRIVATE wmr::build_options)
endif()

add_subdirectory(board)

# The hardware boundary: SerialLink, its Boost.Asio implementation and the in-memory fake.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
# link/src/custom_baud_linux.cpp alone includes <asm/termbits.h> (termios2), which clashes with
# <termios.h>.
add_library(wmr_serial_link STATIC link/src/serial_link.cpp link/src/asio_serial_link.cpp
                                   link/src/fake_serial_link.cpp link/src/baud_rate.cpp
                                   link/src/custom_baud_linux.cpp)
add_library(wmr::serial_link ALIAS wmr_serial_link)
target_include_directories(wmr_serial_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/link/include)
target_compile_features(wmr_serial_link PUBLIC cxx_std_20)
target_link_libraries(wmr_serial_link PUBLIC Boost::headers Threads::Threads
                                      PRIVATE wmr::build_options)

# The host side of the board link as a pure library: the session state machine (handshake, RTT
# probe, watchdog, link quality, FAULTs, statistics) and both role mappings to wmr::model types.
# Bytes and time in, frames and events out: no clock, no DDS, no Asio, no threads.
add_library(wmr_board_session STATIC session/src/board_session.cpp session/src/board_codec.cpp)
add_library(wmr::board_session ALIAS wmr_board_session)
target_include_directories(wmr_board_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/session/include)
target_compile_features(wmr_board_session PUBLIC cxx_std_20)
target_link_libraries(wmr_board_session PUBLIC wmr::serial_protocol wmr::model wmr::gate wmr::metrics
                                        PRIVATE wmr::build_options)

if(WMR_BUILD_DDS)
  # The board emulator: the boards behind a pseudo-terminal.
  add_executable(wmr-board-sim emulator/board_sim_main.cpp emulator/board_sim.cpp
                               emulator/pty.cpp)
  target_include_directories(wmr-board-sim PRIVATE emulator)
  # wmr::dds for --publish-truth only (the emulated robot's true state, for scoring).
  target_link_libraries(wmr-board-sim PRIVATE wmr::board_c wmr::board_constants wmr::board_session
                                              wmr::serial_protocol wmr::scenario wmr::metrics
                                              wmr::plant_codec wmr::app wmr::loop
                                              wmr::dds nlohmann_json::nlohmann_json
                                              wmr::build_options)

  # The bridge: DDS on one side, the board's serial link on the other.
  add_executable(wmr-serial-bridge bridge/main.cpp bridge/bridge_node.cpp)
  target_include_directories(wmr-serial-bridge PRIVATE bridge)
  # wmr::controller_config and wmr::board_constants for live parameters: the scenario's
  # validation (ApplyAssignments) and the board's table (ToBoardParams).
  target_link_libraries(wmr-serial-bridge PRIVATE wmr::board_session wmr::serial_link wmr::scenario wmr::metrics
                                                  wmr::controller_config wmr::parameter_codec
                                                  wmr::board_constants
                                                  wmr::codec wmr::dds wmr::app wmr::loop
                                                  nlohmann_json::nlohmann_json wmr::build_options)

  # A DDS observer for the tests: final and worst-after-settling errors of wmr/ground_truth, and
  # (--scenario) wmr/controller_state against the float law.
  # The board's law offline on recorded samples (tests/serial/hil_session_params.py).
  add_executable(wmr-serial-board-law test/board_law.cpp)
  target_link_libraries(wmr-serial-board-law PRIVATE wmr::board_c wmr::board_constants
                                                     wmr::board_session wmr::scenario CLI11::CLI11
                                                     wmr::build_options)

  add_executable(wmr-serial-truth-observer test/truth_observer.cpp)
  target_link_libraries(wmr-serial-truth-observer PRIVATE wmr::dds wmr::app wmr::codec wmr::scenario
                                                          wmr::controller_core
                                                          nlohmann_json::nlohmann_json
                                                          wmr::build_options)
endif()

if(BUILD_TESTING)
  wmr_add_gtest(wmr_serial_link_test LABEL unit
    SOURCES test/serial_link_test.cpp
    LIBS wmr::serial_link wmr::serial_protocol)
  wmr_add_gtest(wmr_board_c_test LABEL unit
    SOURCES test/board_test.cpp test/board_params_test.cpp
    LIBS wmr::board_c wmr::board_constants wmr::serial_protocol wmr::controller_core)
  # The host session against the board firmware core, in-process over the fake link: no pty, no
  # DDS.
  wmr_add_gtest(wmr_board_session_test LABEL unit
    SOURCES session/test/board_session_test.cpp
    LIBS wmr::board_session wmr::board_c wmr::board_constants wmr::serial_link wmr::controller_core)
  target_include_directories(wmr_board_session_test PRIVATE test)  # same_law.hpp

  if(WMR_BUILD_DDS)
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    foreach(name hil_robot hil_controller fault_injection hil_session_robot hil_session_controller
                 board_answer_delay hil_session_params)
      add_test(NAME it_serial_${name}
               COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/serial/${name}.py)
      # Real time over a pty: a host stall can trip a threshold (scripts/test.sh may rerun once).
      set_tests_properties(it_serial_${name} PROPERTIES LABELS "integration;realtime" TIMEOUT 90
                           ENVIRONMENT "WMR_BUILD_DIR=${PROJECT_BINARY_DIR}")
    endforeach()
  endif()
endif()
