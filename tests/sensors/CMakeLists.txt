add_executable(sensors_test proprio_test.cc dsp_test.cc)
target_link_libraries(sensors_test PRIVATE lagr_sensors GTest::gtest_main PkgConfig::SNDFILE)
target_compile_definitions(sensors_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sensors_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "sensors" TIMEOUT 600)
