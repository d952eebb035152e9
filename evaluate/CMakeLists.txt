# The N-seed evaluation (issues 10 and 11, docs/evaluation.md): the world of each evaluation seed
# (seed derivation, the docs/locales.md priors redrawn, the nuisance-off control), the per-unit
# completion markers and the tables of mean and spread beside the thesis. The command that runs
# the units in a pool of child processes (sweep/pool.h) is tools/evaluate_commands.cc; nothing
# depends on this library but tools/.
add_library(lagr_evaluate world.cc summary.cc unit.cc)
lagr_target_defaults(lagr_evaluate)
target_link_libraries(lagr_evaluate PUBLIC lagr_scenarios lagr_core)
