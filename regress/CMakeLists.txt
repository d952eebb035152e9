# Regression suites (issue 13 item 1): cases x seeds, expectations on trial, signal, lidar and
# camera facts of the resulting TrialLogs, the table, report.md and JUnit XML. Simulates through
# pipeline/ and measures through triallog/; experiment cases run the selection, the proprio
# experiment and the registration of an experiment suite through perception/ and measure them
# (registration against truth/: registration_quality.h). Nothing depends on it but tools/.
add_library(lagr_regress suite.cc metrics.cc run.cc registration_quality.cc experiment_metrics.cc
            extero_truth.cc)
lagr_target_defaults(lagr_regress)
target_link_libraries(lagr_regress PUBLIC lagr_pipeline lagr_report lagr_sensors lagr_perception lagr_scenes lagr_scenarios lagr_triallog lagr_core
                      opencv_imgcodecs)
