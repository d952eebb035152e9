add_test(NAME cli_simulate_behaviour
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:lagrsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_simulate_behaviour PROPERTIES LABELS "cli" TIMEOUT 600
  # Simulating renders the cameras: Mesa's process-lifetime allocations are not leaks of ours.
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sensors/mesa_lsan.supp")
add_test(NAME cli_experiments
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/experiment_cli_test.sh $<TARGET_FILE:lagrsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_experiments PROPERTIES LABELS "cli;slow" TIMEOUT 900)
add_test(NAME cli_projection_check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/projection_check_test.sh $<TARGET_FILE:lagrsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_projection_check PROPERTIES LABELS "cli;slow" TIMEOUT 1200)
add_test(NAME docs_scenario_reference_up_to_date
         COMMAND bash -c "diff <($<TARGET_FILE:lagrsim> schema) <(sed -n '/^| key |/,$p' ${PROJECT_SOURCE_DIR}/docs/scenario_reference.md)")
add_test(NAME docs_experiment_reference_up_to_date
         COMMAND bash -c "diff <($<TARGET_FILE:lagrsim> schema --experiment) <(sed -n '/^| key |/,$p' ${PROJECT_SOURCE_DIR}/docs/experiment_reference.md)")

# Figures and audio of proprioceptive signals, confusion figures (report/).
add_executable(figures_test proprio_figures_test.cc confusion_figure_test.cc)
lagr_target_defaults(figures_test)
target_link_libraries(figures_test PRIVATE lagr_report GTest::gtest_main)
gtest_discover_tests(figures_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS figures)
