# report/ (lagr_report): the experiments' output folders. The figure tests live in tests/tools/
# (figures_test), next to the command-line tests that draw them.
add_executable(report_test experiment_report_test.cc)
lagr_target_defaults(report_test)
target_link_libraries(report_test PRIVATE lagr_report GTest::gtest_main)
lagr_gtest(report_test LABELS report TIMEOUT 120)
