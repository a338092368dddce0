# The plant: a pure core library, and (issue 3) the wmr-plant process around it.
add_subdirectory(core)
