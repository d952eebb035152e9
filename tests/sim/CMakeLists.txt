add_executable(sim_test mujoco_env_test.cc trial_test.cc trial_controller_test.cc vegetation_test.cc
  vehicle_boxes_test.cc)
target_link_libraries(sim_test PRIVATE lagr_sensors GTest::gtest_main)
target_compile_definitions(sim_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sim_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "sim")

# Every thesis locale end to end: a few seconds each in a release build; labelled slow.
add_executable(locales_test locales_test.cc)
target_link_libraries(locales_test PRIVATE lagr_sensors lagr_perception GTest::gtest_main)
target_compile_definitions(locales_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(locales_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "slow;scenario" TIMEOUT 900)
