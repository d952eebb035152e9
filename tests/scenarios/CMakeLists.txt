# Unit tests of the scenario language (scenarios/) and the bad-input corpus in tests/data/bad/.
file(GLOB scenarios_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(scenarios_test ${scenarios_test_sources})
lagr_target_defaults(scenarios_test)
target_link_libraries(scenarios_test PRIVATE lagr_scenarios GTest::gtest_main)
target_compile_definitions(scenarios_test
  PRIVATE LAGR_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_compile_definitions(scenarios_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(scenarios_test PREFIX "scenarios." LABELS config TIMEOUT 10)

# `lagrsim validate` must reject every bad file with exactly its diagnostic, and accept every
# locale of scenarios/locales/.
add_test(NAME validate_cli_bad_corpus
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_corpus.sh $<TARGET_FILE:lagrsim>
          ${PROJECT_SOURCE_DIR}/tests/data/bad ${PROJECT_SOURCE_DIR}/scenarios/locales)
set_tests_properties(validate_cli_bad_corpus PROPERTIES TIMEOUT 300 LABELS "config;cli")

# The same for the bad-suite corpus (tests/data/bad_suites/: NAME.scenario.yaml naming NAME.yaml),
# and every bundled suite of scenarios/suites/ must validate.
add_test(NAME validate_cli_bad_suites
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_suite_corpus.sh $<TARGET_FILE:lagrsim>
          ${PROJECT_SOURCE_DIR}/tests/data/bad_suites ${PROJECT_SOURCE_DIR}/scenarios/suites)
set_tests_properties(validate_cli_bad_suites PROPERTIES TIMEOUT 300 LABELS "config;cli")
