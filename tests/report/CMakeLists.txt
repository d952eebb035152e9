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

# `lagrsim report` in headless Chromium: every figure decoded, every table present, a
# screenshot; bad inputs (tests/report/report_cli.sh). Skipped only without chromium.
add_test(NAME report_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_cli.sh $<TARGET_FILE:lagrsim>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_cli)
set_tests_properties(report_cli PROPERTIES LABELS "report;cli" TIMEOUT 600 SKIP_RETURN_CODE 77)
