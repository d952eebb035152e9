# report/ (lagr_report): the experiments' output folders. The figure tests live in tests/tools/
# (figures_test), next to the command-line tests that draw them.
add_executable(report_test experiment_report_test.cc)
lagr_target_defaults(report_test)
target_link_libraries(report_test PRIVATE lagr_report GTest::gtest_main)
lagr_gtest(report_test LABELS report TIMEOUT 120)

# The HTML page of an output folder: the Markdown subset, embedding, the folder walk.
add_executable(html_report_test html_report_test.cc)
lagr_target_defaults(html_report_test)
target_link_libraries(html_report_test PRIVATE lagr_report GTest::gtest_main opencv_imgcodecs)
target_compile_definitions(html_report_test PRIVATE LAGR_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
lagr_gtest(html_report_test LABELS report TIMEOUT 120)
