# Simulating renders the cameras: Mesa's process-lifetime allocations are not leaks of ours
# (LAGR_MESA_LSAN, tests/CMakeLists.txt) on every test that runs `lagrsim simulate`.
add_test(NAME cli_simulate_behaviour
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:lagrsim>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_simulate_behaviour PROPERTIES LABELS "cli" TIMEOUT 600
  ENVIRONMENT "${LAGR_MESA_LSAN}")
add_test(NAME cli_experiments
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/experiment_cli_test.sh $<TARGET_FILE:lagrsim>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_experiments PROPERTIES LABELS "cli;scenario;slow" TIMEOUT 900
  ENVIRONMENT "${LAGR_MESA_LSAN}")
add_test(NAME cli_projection_check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/projection_check_test.sh $<TARGET_FILE:lagrsim>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_projection_check PROPERTIES LABELS "cli;scenario;slow" TIMEOUT 1200
  ENVIRONMENT "${LAGR_MESA_LSAN}")
add_test(NAME docs_scenario_reference_up_to_date
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_reference_test.sh $<TARGET_FILE:lagrsim>
                 ${PROJECT_SOURCE_DIR}/docs/scenario_reference.md)
add_test(NAME docs_experiment_reference_up_to_date
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_reference_test.sh $<TARGET_FILE:lagrsim>
                 ${PROJECT_SOURCE_DIR}/docs/experiment_reference.md --experiment)
set_tests_properties(docs_scenario_reference_up_to_date docs_experiment_reference_up_to_date
  PROPERTIES LABELS "docs;cli" TIMEOUT 60)

# Figures and audio of proprioceptive signals, confusion figures (report/).
add_executable(figures_test proprio_figures_test.cc confusion_figure_test.cc)
lagr_target_defaults(figures_test)
target_link_libraries(figures_test PRIVATE lagr_report GTest::gtest_main)
lagr_gtest(figures_test LABELS figures tools TIMEOUT 300)
