# Scenario -> TrialLog: simulate one scenario, the batch of several, the locale cache of the
# experiment suites. Runs the simulator (sim/, sensors/) and writes through triallog/.
add_library(lagr_pipeline simulate.cc assemble.cc extero.cc proprio_sinks.cc batch.cc
                          locale_cache.cc)
lagr_target_defaults(lagr_pipeline)
target_link_libraries(lagr_pipeline PUBLIC lagr_sensors lagr_sim lagr_perception lagr_triallog lagr_core)
