# wmr::loop: the fixed-period loop on absolute deadlines and its pacing policies. No DDS.
add_library(wmr_loop
  include/wmr/loop/cycle.hpp
  include/wmr/loop/lockstep.hpp
  include/wmr/loop/pacer.hpp
  include/wmr/loop/periodic_executor.hpp
  src/cycle.cpp
  src/lockstep.cpp
  src/pacer.cpp
  src/periodic_executor.cpp)
add_library(wmr::loop ALIAS wmr_loop)
target_include_directories(wmr_loop PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wmr_loop PRIVATE wmr::metrics wmr::build_options)
target_compile_features(wmr_loop PUBLIC cxx_std_20)

if(BUILD_TESTING)
  wmr_add_gtest(wmr_loop_test LABEL unit
    SOURCES test/periodic_executor_test.cpp test/cycle_test.cpp
    LIBS wmr::loop)
endif()
