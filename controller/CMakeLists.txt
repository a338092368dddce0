# The controllers: a pure core library, and (issue 3) the wmr-controller process around it.
add_subdirectory(core)
