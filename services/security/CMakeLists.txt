# wmr::security: the DDS Security properties of a PKI made by scripts/make-pki.sh and the check of
# its files (OpenSSL's libcrypto, no DDS). services/dds applies them to a participant.
find_package(OpenSSL REQUIRED)
add_library(wmr_security include/wmr/security/pki.hpp src/pki.cpp)
add_library(wmr::security ALIAS wmr_security)
target_include_directories(wmr_security PUBLIC include)
target_link_libraries(wmr_security PRIVATE OpenSSL::Crypto wmr::build_options)

if(BUILD_TESTING)
  # Two real PKIs made once by the script (openssl, ~3 s) before the cases, which only read them.
  set(pki_dir ${CMAKE_CURRENT_BINARY_DIR}/test-pki)
  add_test(NAME wmr_security_make_test_pki
           COMMAND sh -c "rm -rf '${pki_dir}' && bash '${PROJECT_SOURCE_DIR}/scripts/make-pki.sh' '${pki_dir}/session' --components plant,controller >/dev/null && bash '${PROJECT_SOURCE_DIR}/scripts/make-pki.sh' '${pki_dir}/other' --components plant >/dev/null")
  set_tests_properties(wmr_security_make_test_pki PROPERTIES LABELS unit FIXTURES_SETUP wmr_test_pki)
  add_executable(wmr_security_pki_test test/pki_test.cpp)
  target_link_libraries(wmr_security_pki_test PRIVATE wmr::security GTest::gtest GTest::gtest_main
                                                      wmr::build_options)
  target_compile_definitions(wmr_security_pki_test PRIVATE WMR_TEST_PKI="${pki_dir}")
  gtest_discover_tests(wmr_security_pki_test PROPERTIES LABELS unit TIMEOUT 300
                       FIXTURES_REQUIRED wmr_test_pki DISCOVERY_TIMEOUT 60)
  add_dependencies(wmr_unit_tests wmr_security_pki_test)
endif()
