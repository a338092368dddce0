# The serial bridge between wmr-hil and the robot's main board (issue 5). protocol/ is the
# board link protocol (PROTOCOL.md): a plain-C board half and a C++ host half, no I/O.
add_subdirectory(protocol)
