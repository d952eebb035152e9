# The shared core: atomic files, ParallelFor, DSP, geometry, formatting, progress, seeded streams.
# Depends on nothing of ours (checked by tests/core/check_core_deps.sh).
add_library(lagr_core atomic_file.cc parallel.cc format.cc progress.cc dsp.cc rng.cc)
lagr_target_defaults(lagr_core)
target_link_libraries(lagr_core PUBLIC Threads::Threads)
