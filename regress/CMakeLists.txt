# Regression suites (issue 13 item 1): cases x seeds, expectations on trial, signal, lidar and
# camera facts of the resulting TrialLogs, the table, report.md and JUnit XML. Simulates through
# pipeline/ and measures through triallog/; nothing depends on it but tools/.
add_library(lagr_regress suite.cc metrics.cc run.cc)
lagr_target_defaults(lagr_regress)
target_link_libraries(lagr_regress PUBLIC lagr_pipeline lagr_scenarios lagr_triallog lagr_core)
