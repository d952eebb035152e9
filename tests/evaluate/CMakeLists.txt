# The N-seed evaluation (evaluate/, `lagrsim evaluate`): the seed's world, the control, markers
# and tables (evaluate_test, fast); the command end to end on a reduced suite of four cheap
# locales (evaluate_cli.sh): bad arguments (exact messages, nothing written), --jobs 1 and 2
# byte-identical, a rerun runs nothing, a damaged unit is redone alone.
add_executable(evaluate_test evaluate_test.cc)
lagr_target_defaults(evaluate_test)
target_link_libraries(evaluate_test PRIVATE lagr_evaluate GTest::gtest_main)
target_compile_definitions(evaluate_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(evaluate_test LABELS evaluate TIMEOUT 120)

set(evaluate_cli ${CMAKE_CURRENT_SOURCE_DIR}/evaluate_cli.sh)
foreach(mode bad pool)
  add_test(NAME evaluate_cli_${mode}
           COMMAND bash ${evaluate_cli} $<TARGET_FILE:lagrsim> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/cli_${mode} ${mode})
  set_tests_properties(evaluate_cli_${mode} PROPERTIES LABELS "evaluate;cli" TIMEOUT 1200)
endforeach()
set_tests_properties(evaluate_cli_pool PROPERTIES LABELS "evaluate;cli;slow")
