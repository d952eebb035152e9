# Scenario -> TrialLog (pipeline/): the batch runner, the signal sinks, the refusal of an existing
# log; fast.
add_executable(pipeline_test pipeline_test.cc)
lagr_target_defaults(pipeline_test)
target_link_libraries(pipeline_test PRIVATE lagr_pipeline GTest::gtest_main)
target_compile_definitions(pipeline_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(pipeline_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "pipeline")

# Every thesis locale end to end: a few seconds each in a release build; labelled slow.
add_executable(locales_test locales_test.cc)
lagr_target_defaults(locales_test)
target_link_libraries(locales_test PRIVATE lagr_pipeline GTest::gtest_main)
target_compile_definitions(locales_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(locales_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "slow;scenario;pipeline"
                     TIMEOUT 900)
