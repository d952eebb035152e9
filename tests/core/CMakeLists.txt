# Unit tests of the shared core (core/).
file(GLOB core_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(core_test ${core_test_sources})
lagr_target_defaults(core_test)
target_link_libraries(core_test PRIVATE lagr_core GTest::gtest_main)
lagr_gtest(core_test PREFIX "core." LABELS core TIMEOUT 60)

add_test(NAME core_has_no_project_dependency
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_core_deps.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(core_has_no_project_dependency PROPERTIES TIMEOUT 30 LABELS "core;boundary")
