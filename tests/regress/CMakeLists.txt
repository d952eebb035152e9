# Regression suites (regress/): the spec loader and its bad-spec corpus, the checks, the report
# and the JUnit XML on the hand-made TrialLog of tests/data; fast.
add_executable(regress_test regress_test.cc)
lagr_target_defaults(regress_test)
target_link_libraries(regress_test PRIVATE lagr_regress GTest::gtest_main)
target_compile_definitions(regress_test PRIVATE LAGR_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
                                                LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(regress_test LABELS regress TIMEOUT 300)

# The command end to end (tests/regress/regress_cli.sh): a broken expectation and a bad spec
# (fast), the CI suite at 1 and 2 threads (simulates two short locales without extero, ~1 min:
# label scenario) and the full thesis suite (seven locales with lidar and cameras: slow).
set(regress_cli ${CMAKE_CURRENT_SOURCE_DIR}/regress_cli.sh)
foreach(mode broken bad)
  add_test(NAME regress_cli_${mode}
           COMMAND bash ${regress_cli} $<TARGET_FILE:lagrsim> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/cli_${mode} ${mode})
  set_tests_properties(regress_cli_${mode} PROPERTIES LABELS "regress;cli" TIMEOUT 120)
endforeach()
add_test(NAME regress_ci_suite
         COMMAND bash ${regress_cli} $<TARGET_FILE:lagrsim> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/ci_suite ci)
set_tests_properties(regress_ci_suite PROPERTIES LABELS "regress;scenario" TIMEOUT 600
                     ENVIRONMENT "${LAGR_MESA_LSAN}")
add_test(NAME regress_thesis_suite
         COMMAND bash ${regress_cli} $<TARGET_FILE:lagrsim> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/thesis_suite thesis)
set_tests_properties(regress_thesis_suite PROPERTIES LABELS "regress;slow" TIMEOUT 3600
                     ENVIRONMENT "${LAGR_MESA_LSAN}")

# The thesis's experiments (selection, proprio with its winner, registration of seven locales)
# bounded by scenarios/regression/thesis_experiments.yaml: label `full`, not in CI's run.
add_test(NAME regress_thesis_experiments
         COMMAND $<TARGET_FILE:lagrsim> regress ${PROJECT_SOURCE_DIR}/scenarios/regression/thesis_experiments.yaml
                 --out ${CMAKE_CURRENT_BINARY_DIR}/thesis_experiments)
set_tests_properties(regress_thesis_experiments PROPERTIES LABELS "regress;full" TIMEOUT 5400
                     ENVIRONMENT "${LAGR_MESA_LSAN}")

# A terrain map against the scene's own class map (regress/registration_quality.h), on one
# simulated locale without lidar and cameras (about 10 s).
add_executable(terrain_map_scene_test terrain_map_scene_test.cc)
lagr_target_defaults(terrain_map_scene_test)
target_link_libraries(terrain_map_scene_test PRIVATE lagr_regress GTest::gtest_main opencv_imgcodecs)
target_compile_definitions(terrain_map_scene_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(terrain_map_scene_test LABELS regress scenario TIMEOUT 600 ENVIRONMENT "${LAGR_MESA_LSAN}")

# Registration quality against the scene's class map beside the hit part's class (a veg2-1
# trial with lidar and cameras, about a minute).
add_executable(registration_class_map_test registration_class_map_test.cc)
lagr_target_defaults(registration_class_map_test)
target_link_libraries(registration_class_map_test PRIVATE lagr_regress GTest::gtest_main)
target_compile_definitions(registration_class_map_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(registration_class_map_test LABELS regress scenario slow TIMEOUT 900 ENVIRONMENT "${LAGR_MESA_LSAN}")
