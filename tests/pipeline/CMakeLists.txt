# Scenario -> TrialLog (pipeline/): the batch runner, the signal sinks, the refusal of an existing
# log; fast.
add_executable(pipeline_test pipeline_test.cc)
lagr_target_defaults(pipeline_test)
target_link_libraries(pipeline_test PRIVATE lagr_pipeline GTest::gtest_main)
target_compile_definitions(pipeline_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(pipeline_test LABELS pipeline TIMEOUT 600 ENVIRONMENT "${LAGR_MESA_LSAN}")

# Every thesis locale end to end: a few seconds each in a release build; scenario-level, slow.
# The simulation renders the cameras (OSMesa).
add_executable(locales_test locales_test.cc)
lagr_target_defaults(locales_test)
target_link_libraries(locales_test PRIVATE lagr_pipeline lagr_perception GTest::gtest_main)
target_compile_definitions(locales_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(locales_test LABELS pipeline scenario slow TIMEOUT 900 ENVIRONMENT "${LAGR_MESA_LSAN}")

# A short scenario written and read back whole (TrialLog, signals, lidar, cameras): fast, so the
# ASan pass covers the writer and the readers end to end.
add_executable(short_trial_test short_trial_test.cc)
lagr_target_defaults(short_trial_test)
target_link_libraries(short_trial_test PRIVATE lagr_pipeline lagr_perception GTest::gtest_main)
lagr_gtest(short_trial_test LABELS pipeline triallog e2e TIMEOUT 900 ENVIRONMENT "${LAGR_MESA_LSAN}")
