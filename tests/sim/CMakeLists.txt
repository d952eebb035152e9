add_executable(sim_test mujoco_env_test.cc trial_test.cc trial_controller_test.cc vegetation_test.cc
  vehicle_boxes_test.cc tyre_contact_test.cc)
lagr_target_defaults(sim_test)
target_link_libraries(sim_test PRIVATE lagr_sim lagr_sensors GTest::gtest_main)
target_compile_definitions(sim_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(sim_test LABELS sim TIMEOUT 600)
