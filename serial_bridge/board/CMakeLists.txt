# The board's constant table on the host side (C++): the controller's parameters in the
# firmware's Q8.24 format. Above the C core and controller/core, below the emulator and tests.
add_library(wmr_board_constants STATIC board_constants.cpp)
add_library(wmr::board_constants ALIAS wmr_board_constants)
target_include_directories(wmr_board_constants PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmr_board_constants PUBLIC wmr::board_c wmr::controller_core wmr::model
                      wmr::serial_protocol
                      PRIVATE wmr::build_options)
