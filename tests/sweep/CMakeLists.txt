# Sweeps (sweep/): the spec loader, point states, scripts (sweep_test, fast), and the command end
# to end (sweep_cli.sh): bad specs, the pool (determinism across --jobs, a rerun, a SIGKILLed
# sweep resumed), faults (SIGKILL, RLIMIT_FSIZE, a failing point, damaged markers) and a real
# one-node Slurm the test starts on loopback (label slurm). Each CLI mode runs 12 points of about
# a second of simulation, a few times over.
add_executable(sweep_test sweep_test.cc)
lagr_target_defaults(sweep_test)
target_link_libraries(sweep_test PRIVATE lagr_sweep GTest::gtest_main)
target_compile_definitions(sweep_test PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lagr_gtest(sweep_test LABELS sweep TIMEOUT 300)

set(sweep_cli ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli.sh)
foreach(mode bad pool faults slurm)
  add_test(NAME sweep_cli_${mode}
           COMMAND bash ${sweep_cli} $<TARGET_FILE:lagrsim> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/cli_${mode} ${mode})
  set_tests_properties(sweep_cli_${mode} PROPERTIES LABELS "sweep;cli;slow" TIMEOUT 900)
endforeach()
# bad runs no point: fast, also under ASan. pool, faults and slurm run 30-50 point processes each
# (1-2.5 min on the release build, in its default run; `slow` keeps them out of the ASan pass,
# where every process loads libtorch for seconds).
set_tests_properties(sweep_cli_bad PROPERTIES LABELS "sweep;cli")
set_tests_properties(sweep_cli_slurm PROPERTIES LABELS "sweep;cli;slurm;slow" RUN_SERIAL TRUE)
