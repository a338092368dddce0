# wmr::dds: participants from XML profiles only, an RAII node, endpoint status listeners.
# Links wmr::idl, which idl/ defines; it may be configured after services/ (the default component
# order), which is fine: target names are resolved at generate time.
if(NOT WMR_BUILD_DDS)
  return()
endif()
find_package(fastrtps 2.9 REQUIRED)

add_library(wmr_dds
  include/wmr/dds/endpoint_status.hpp
  include/wmr/dds/health_reporter.hpp
  include/wmr/dds/node.hpp
  include/wmr/dds/participant_factory.hpp
  include/wmr/dds/participant_limit.hpp
  include/wmr/dds/participant_watch.hpp
  include/wmr/dds/profiles.hpp
  include/wmr/dds/stamp.hpp
  include/wmr/dds/topic_traits.hpp
  include/wmr/dds/writer_id.hpp
  src/endpoint_status.cpp
  src/health_reporter.cpp
  src/node.cpp
  src/participant_factory.cpp
  src/participant_limit.cpp
  src/participant_watch.cpp
  src/profiles.cpp)
add_library(wmr::dds ALIAS wmr_dds)
target_include_directories(wmr_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wmr_dds PUBLIC wmr::idl wmr::codec wmr::app wmr::gate wmr::security fastrtps
  PRIVATE wmr::build_options)
# Fallback location of the shipped profiles for build-tree runs (see FindShippedProfilesFile).
target_compile_definitions(wmr_dds PRIVATE
  WMR_DDS_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config/dds")
install(FILES ${PROJECT_SOURCE_DIR}/config/dds/loopback.xml ${PROJECT_SOURCE_DIR}/config/dds/shm.xml
              ${PROJECT_SOURCE_DIR}/config/dds/datasharing.xml
              ${PROJECT_SOURCE_DIR}/config/dds/loopback-fleet.xml
        DESTINATION share/wmr_hil/dds)

if(BUILD_TESTING)
  # Pure: the listeners' counting, no participant.
  wmr_add_gtest(wmr_dds_status_test LABEL unit
    SOURCES test/endpoint_status_test.cpp
    LIBS wmr::dds)
  wmr_add_gtest(wmr_dds_health_schedule_test LABEL unit
    SOURCES test/health_schedule_test.cpp
    LIBS wmr::dds)
  # Two nodes in one process over the shipped loopback profile.
  wmr_add_gtest(wmr_dds_node_test LABEL integration
    SOURCES test/node_test.cpp test/test_support.hpp
    LIBS wmr::dds wmr::idl_test_samples)
  # What leaves the process: locators, sockets, interface counters.
  wmr_add_gtest(wmr_dds_loopback_test LABEL integration
    SOURCES test/loopback_test.cpp test/test_support.hpp
    LIBS wmr::dds wmr::idl_test_samples)
  # Profile resolution: explicit path, FASTRTPS_DEFAULT_PROFILES_FILE, the SHM-only profile.
  # Separate binaries: Fast DDS's profile store is per process.
  wmr_add_gtest(wmr_dds_profiles_env_test LABEL integration
    SOURCES test/profiles_env_test.cpp test/test_support.hpp
    LIBS wmr::dds wmr::idl_test_samples)
  wmr_add_gtest(wmr_dds_shm_test LABEL integration
    SOURCES test/shm_test.cpp test/test_support.hpp
    LIBS wmr::dds wmr::idl_test_samples)
endif()
