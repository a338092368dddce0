# The controllers: a pure core library, its configuration reader, and (issue 3) the
# wmr-controller process.
add_subdirectory(core)
add_subdirectory(config)
