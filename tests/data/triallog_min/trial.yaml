format: lagrsim-triallog
# a minimal TrialLog written by hand, as one would from real robot data
version: 1
locale: {id: handmade, role: current}
robot:
  wheel_track_m: 0.66
  wheel_radius_m: 0.195
  bumper_front_x_m: 0.42
procedure: {speed_mps: 0.5, waypoint_spacing_m: 2.0}
duration_s: 3.0
end: {reason: stall}
stops:
  - {index: 0, waypoint: 0, t_start: 0.0, t_end: 0.5, x: 0.0, y: 0.0, yaw: 0.0}
  - {index: 1, waypoint: 1, t_start: 1.5, t_end: 2.0, x: 0.5, y: 0.0, yaw: 0.0}
moving_intervals:
  - {index: 0, to_waypoint: 1, t_start: 0.5, t_end: 1.5, t_cv_start: 0.6, t_cv_end: 1.2}
  - {index: 1, to_waypoint: -1, t_start: 2.0, t_end: 3.0, t_cv_start: 2.1, t_cv_end: 2.8}
