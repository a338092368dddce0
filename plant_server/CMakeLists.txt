# The plant: a pure core library, its configuration reader, and (issue 3) the wmr-plant process.
add_subdirectory(core)
add_subdirectory(config)
