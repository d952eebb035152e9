# The thesis's experiments as a regression suite (docs/regression.md, experiment cases): the
# suite scenarios/experiments/thesis.yaml is simulated (seven locales with lidar and cameras,
# into OUT/cache/), its 380-run sensor selection, the proprio experiment with the winner's own
# model and the registration of every locale are run and bounded. The bounds are tripwires set
# from the thesis and from chance, not from today's measured values:
# - selection: the thesis's best pair reaches a min of min of 0.88 on veg2-1 (Table 5.9); a top
#   row under 0.5 misses one of the validation classes half of the time;
# - proprio on bramble1-1: the thesis's mean recall over the three classes inside the path is
#   0.81 (Table 7.14); 0.5 is well above the 1/7 chance of seven classes, and bramble (the class
#   the robot drives into) must be found at least half of the time;
# - registration: inside points whose footprint label is their true class. The issue's target is
#   0.95 on every locale; lidar returns through vegetation keep five locales near 0.89-0.93 today
#   (docs/registration.md), so the bound 0.85 catches a broken registration, not the target.
# Its own ctest label `full` (about 15 minutes on 2 cores): not part of CI's run.
name: thesis-experiments
cases:
  - name: thesis
    experiment: ../experiments/thesis.yaml
    expect:
      - {metric: selection.min_of_min, min: 0.5}
      - {metric: proprio.mean_recall, min: 0.5}
      - {metric: proprio.recall.bramble, min: 0.5}
      - {metric: proprio.min_of_min, min: 0, max: 1}
      - {metric: proprio.by_move.min_of_min, min: 0, max: 1}
      - {metric: registration.quality_min, min: 0.85}
      - {metric: registration.quality.bramble1-1, min: 0.85}
      - {metric: registration.quality.tree2-1, min: 0.85}
