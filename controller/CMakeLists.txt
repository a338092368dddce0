# The controllers: a pure core library, its configuration reader, and the wmr-controller process.
add_subdirectory(core)
add_subdirectory(config)

if(WMR_BUILD_DDS)
  add_executable(wmr-controller src/main.cpp src/controller_node.cpp)
  target_link_libraries(wmr-controller PRIVATE wmr::scenario wmr::codec wmr::parameter_codec wmr::dds wmr::app
                                               nlohmann_json::nlohmann_json wmr::build_options)
endif()
