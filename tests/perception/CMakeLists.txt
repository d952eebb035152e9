add_executable(perception_test features_test.cc metrics_test.cc mode_filter_test.cc classifier_test.cc)
lagr_target_defaults(perception_test)
target_sources(perception_test PRIVATE clock_sync_test.cc dataset_test.cc selection_runs_test.cc
                                       seams_test.cc experiment_suite_test.cc
                                       patch_features_test.cc)
# Fold assignment of the cross-validated proprio experiments.
target_sources(perception_test PRIVATE cross_validation_test.cc)
# Registration and the vision experiments on hand-made logs (vision_test_log.h).
target_sources(perception_test PRIVATE registration_test.cc vision_experiment_test.cc
                                       vision_test_log.cc)
target_link_libraries(perception_test PRIVATE lagr_perception GTest::gtest_main)
target_compile_definitions(perception_test
                           PRIVATE LAGR_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
                                   LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(perception_test LABELS perception TIMEOUT 300)

# DESIGN.md boundary 1 and the one owner of the TrialLog: perception builds and links without
# the simulator and includes only core/, triallog/, perception/; only triallog/ handles TrialLog
# files; core/ depends on nothing. The self-test plants each violation in a copy of the tree.
add_test(NAME perception_boundary
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_boundary.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:perception_test>)
set_tests_properties(perception_boundary PROPERTIES LABELS "perception;boundary" TIMEOUT 120)
add_test(NAME perception_boundary_selftest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_boundary_selftest.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:perception_test> $<TARGET_FILE:sim_test>)
set_tests_properties(perception_boundary_selftest PROPERTIES LABELS "perception;boundary" TIMEOUT 300)

# Clock-sync accuracy on a simulated thesis locale (about 6 s to simulate with lagrsim, then the
# ClockSyncLocale test reads it): scenario-level, slow. The simulation renders the cameras.
if(TARGET lagrsim)
  add_test(NAME perception_sync_locale
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sync_locale.sh $<TARGET_FILE:lagrsim>
                   ${PROJECT_SOURCE_DIR}/scenarios/locales/bramble1-1.yaml
                   $<TARGET_FILE:perception_test>)
  set_tests_properties(perception_sync_locale PROPERTIES LABELS "perception;scenario;slow"
                       TIMEOUT 900 ENVIRONMENT "${LAGR_MESA_LSAN}")
endif()

# Patch features of thesis §6.1: the Gabor bank and the VAE (libtorch, via lagr_perception).
add_executable(perception_vae_test vae_plugin_test.cc gabor_test.cc vae_test.cc)
lagr_target_defaults(perception_vae_test)
target_link_libraries(perception_vae_test PRIVATE lagr_perception opencv_imgcodecs GTest::gtest_main)
lagr_gtest(perception_vae_test LABELS perception TIMEOUT 600)

# Only the VAE plugin links libtorch; lagrsim runs without it and refuses VAE work clearly
# (perception/vae_plugin.h).
if(TARGET lagrsim)
  add_test(NAME perception_no_torch
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_torch.sh $<TARGET_FILE:lagrsim>
                   $<TARGET_FILE:lagr_vae_torch> $<TARGET_FILE:perception_test>
                   $<TARGET_FILE:perception_vae_test>)
  set_tests_properties(perception_no_torch PROPERTIES LABELS "perception;boundary" TIMEOUT 120)
endif()
