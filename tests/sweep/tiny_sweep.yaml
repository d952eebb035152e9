# The sweep of the sweep tests (tests/sweep/sweep_cli.sh): 2 speeds x 2 final-drive limits x
# 3 seeds = 12 points on the cheap tiny.yaml (about a second of simulation each).
name: tiny
scenario: tiny.yaml
keep_logs: false
grid:
  trial.speed_mps: [0.4, 0.6]
  trial.final_drive_m: [0.5, 3]
seeds: [1, 2, 3]
metrics: [stops, end_reason, duration_s, final_drive_m, classes_labelled, signal.imu-xAccel.rms]
