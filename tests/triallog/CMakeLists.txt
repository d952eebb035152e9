# The TrialLog format: reader, writer, codecs, calibration; on hand-written logs and bad inputs.
add_executable(triallog_test trial_log_test.cc proprio_io_test.cc lidar_io_test.cc writer_test.cc
                            camera_io_test.cc)
lagr_target_defaults(triallog_test)
target_link_libraries(triallog_test PRIVATE lagr_triallog GTest::gtest_main)
target_compile_definitions(triallog_test PRIVATE LAGR_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(triallog_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "triallog")
