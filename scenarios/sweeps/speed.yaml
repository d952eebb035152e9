# An example sweep (docs/sweeps.md): how the trial speed changes the drive into bramble, the
# bumper microphone and the axle accelerometer, on the CI suite's wood1-8 case (its scenario,
# without lidar and cameras) over three speeds x two seeds = 6 points.
#   lagrsim sweep scenarios/sweeps/speed.yaml --out out/sweeps/speed --jobs 2
#   lagrsim sweep scenarios/sweeps/speed.yaml --out out/sweeps/speed --slurm [--partition P]
name: speed
case: {suite: ../regression/ci.yaml, name: wood1-8}
grid:
  trial.speed_mps: [0.3, 0.5, 0.8]
seeds: [108, 109]
metrics: [stops, end_reason, duration_s, final_drive_m, signal.vt500-bumper.rms,
          signal.adxl-axle-up.rms]
