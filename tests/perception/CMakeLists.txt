add_executable(perception_test features_test.cc metrics_test.cc mode_filter_test.cc classifier_test.cc)
lagr_target_defaults(perception_test)
target_sources(perception_test PRIVATE clock_sync_test.cc dataset_test.cc)
target_link_libraries(perception_test PRIVATE lagr_perception GTest::gtest_main)
target_compile_definitions(perception_test PRIVATE LAGR_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(perception_test DISCOVERY_TIMEOUT 60)

# DESIGN.md boundary 1 and the one owner of the TrialLog: perception builds and links without
# the simulator and includes only core/, triallog/, perception/; only triallog/ handles TrialLog
# files; core/ depends on nothing. The self-test plants each violation in a copy of the tree.
add_test(NAME perception_boundary
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_boundary.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:perception_test>)
set_tests_properties(perception_boundary PROPERTIES LABELS "perception;boundary")
add_test(NAME perception_boundary_selftest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_boundary_selftest.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:perception_test> $<TARGET_FILE:sim_test>)
set_tests_properties(perception_boundary_selftest PROPERTIES LABELS "perception;boundary")

# Clock-sync accuracy on a simulated thesis locale (about 6 s to simulate with lagrsim, then the
# ClockSyncLocale test reads it): label slow.
if(TARGET lagrsim)
  add_test(NAME perception_sync_locale
           COMMAND bash -c "set -e; d=$(mktemp -d); trap 'rm -rf \"$d\"' EXIT; \"$0\" simulate \"$1\" --out \"$d/log\" > /dev/null; LAGR_SYNC_LOG=\"$d/log\" \"$2\" --gtest_filter=ClockSyncLocale.*"
                   $<TARGET_FILE:lagrsim> ${PROJECT_SOURCE_DIR}/scenarios/locales/bramble1-1.yaml
                   $<TARGET_FILE:perception_test>)
  set_tests_properties(perception_sync_locale PROPERTIES LABELS slow TIMEOUT 900)
endif()
