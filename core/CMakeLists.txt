# The shared core: atomic files, ParallelFor and WorkerPool, DSP, geometry, formatting, progress,
# per-stage profiles, seeded streams,
# the strict config reader (config_io.h: YAML through yaml-cpp, file:line:col diagnostics).
# Depends on nothing of ours (checked by tests/core/check_core_deps.sh).
add_library(lagr_core atomic_file.cc parallel.cc format.cc progress.cc profile.cc dsp.cc rng.cc config_io.cc
            executable.cc)
lagr_target_defaults(lagr_core)
target_link_libraries(lagr_core PUBLIC Threads::Threads yaml-cpp)
