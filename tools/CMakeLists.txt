add_executable(lagrsim lagrsim_main.cc experiment_commands.cc import_commands.cc)
lagr_target_defaults(lagrsim)
# Regression suites (issue 13 item 1).
target_sources(lagrsim PRIVATE regress_commands.cc)
target_link_libraries(lagrsim PRIVATE lagr_regress)
# Sweeps: the local pool and Slurm job arrays (issue 13 items 2 and 3).
target_sources(lagrsim PRIVATE sweep_commands.cc)
target_link_libraries(lagrsim PRIVATE lagr_sweep)
target_link_libraries(lagrsim PRIVATE lagr_scenarios lagr_scenes lagr_pipeline lagr_report lagr_importers
                      opencv_imgcodecs Threads::Threads)
# `lagrsim evaluate`: the N-seed evaluation (tools/evaluate_commands.h, evaluate/).
target_sources(lagrsim PRIVATE evaluate_commands.cc)
target_link_libraries(lagrsim PRIVATE lagr_evaluate)
# `lagrsim train-vae` (tools/vae_commands.h).
target_sources(lagrsim PRIVATE vae_commands.cc)

add_executable(lagrsim_bench bench_physics.cc)
lagr_target_defaults(lagrsim_bench)
target_link_libraries(lagrsim_bench PRIVATE lagr_sensors lagr_sim)
target_compile_definitions(lagrsim_bench PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(lagrsim_bench_proprio bench_proprio.cc)
lagr_target_defaults(lagrsim_bench_proprio)
target_link_libraries(lagrsim_bench_proprio PRIVATE lagr_pipeline)
target_compile_definitions(lagrsim_bench_proprio PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One whole trial with every sensor, writing included: real-time factor and per-stage profile.
add_executable(lagrsim_bench_trial bench_trial.cc)
lagr_target_defaults(lagrsim_bench_trial)
target_link_libraries(lagrsim_bench_trial PRIVATE lagr_pipeline)
target_compile_definitions(lagrsim_bench_trial PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Training time of the sensor-selection classifier (perception/classifier).
add_executable(lagrsim_bench_classifier bench_classifier.cc)
lagr_target_defaults(lagrsim_bench_classifier)
target_link_libraries(lagrsim_bench_classifier PRIVATE lagr_perception)

# Frames per second of the camera renderer (sensors/camera.h) on a >= 1 M-triangle locale.
add_executable(lagrsim_bench_camera bench_camera.cc)
lagr_target_defaults(lagrsim_bench_camera)
target_link_libraries(lagrsim_bench_camera PRIVATE lagr_sensors lagr_sim)
target_compile_definitions(lagrsim_bench_camera PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Embree rays/s against MuJoCo's mj_ray on the same >= 1 M-triangle locale, and one stop's scan.
add_executable(lagrsim_bench_lidar bench_lidar.cc)
lagr_target_defaults(lagrsim_bench_lidar)
target_link_libraries(lagrsim_bench_lidar PRIVATE lagr_sensors lagr_sim)
target_compile_definitions(lagrsim_bench_lidar PRIVATE LAGR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Training and encoding patches/s of the VAE (perception/vae_net.h) against a naive NCHW version
# and the FLOP bound measured in the same run.
add_executable(lagrsim_bench_vae bench_vae.cc)
lagr_target_defaults(lagrsim_bench_vae)
target_link_libraries(lagrsim_bench_vae PRIVATE lagr_perception_vae)
