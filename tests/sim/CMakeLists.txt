add_executable(sim_test mujoco_env_test.cc trial_test.cc trial_controller_test.cc vegetation_test.cc
  vehicle_boxes_test.cc)
target_link_libraries(sim_test PRIVATE lagr_sensors GTest::gtest_main)
target_compile_definitions(sim_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(sim_test LABELS sim TIMEOUT 600)

# Every thesis locale end to end: a few seconds each in a release build; scenario-level, slow.
# The simulation renders the cameras (OSMesa).
add_executable(locales_test locales_test.cc)
target_link_libraries(locales_test PRIVATE lagr_sensors lagr_perception GTest::gtest_main)
target_compile_definitions(locales_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(locales_test LABELS sim scenario slow TIMEOUT 900 ENVIRONMENT "${LAGR_MESA_LSAN}")

# A short scenario written and read back whole (TrialLog, signals, lidar, cameras): fast, so the
# ASan pass covers the writer and the readers end to end.
add_executable(short_trial_test short_trial_test.cc)
lagr_target_defaults(short_trial_test)
target_link_libraries(short_trial_test PRIVATE lagr_sensors lagr_perception GTest::gtest_main)
lagr_gtest(short_trial_test LABELS sim triallog e2e TIMEOUT 900 ENVIRONMENT "${LAGR_MESA_LSAN}")
