# What the processes share. model, gate and metrics are pure (Eigen only); config reads YAML;
# dds and loop are the runtime of the DDS processes.
set(WMR_SERVICES "model;gate;config;metrics;app;security;codec;dds;loop" CACHE STRING "services/ sub-libraries to build")
foreach(sub IN LISTS WMR_SERVICES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
# wmr::dds links wmr::security: a build tree configured before it existed has a cached list
# without it.
if("dds" IN_LIST WMR_SERVICES AND NOT "security" IN_LIST WMR_SERVICES)
  add_subdirectory(security)
endif()
