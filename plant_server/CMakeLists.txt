# The plant: a pure core library, its configuration reader, and the wmr-plant process.
add_subdirectory(core)
add_subdirectory(config)

if(WMR_BUILD_DDS)
  add_subdirectory(codec)
  add_executable(wmr-plant src/main.cpp src/plant_node.cpp)
  target_link_libraries(wmr-plant PRIVATE wmr::scenario wmr::metrics wmr::codec wmr::plant_codec wmr::dds wmr::loop wmr::app
                                          nlohmann_json::nlohmann_json wmr::build_options)
endif()
