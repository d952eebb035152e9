# Sweeps (issue 13 items 2 and 3): sweep specs (a base scenario or regression case, a grid or
# list of scenario-key overrides, seeds, regress metrics), each point run by a child process with
# an atomic result and a completion marker, a local pool of child processes, Slurm job arrays,
# and the merged results table. Measures through regress/; nothing depends on it but tools/.
add_library(lagr_sweep spec.cc point.cc merge.cc pool.cc slurm.cc)
lagr_target_defaults(lagr_sweep)
target_link_libraries(lagr_sweep PUBLIC lagr_regress lagr_pipeline lagr_scenarios lagr_core)
