# evaluate simulates every locale at each seed: a locale given as a log is refused.
name: by-log
locales:
  - {name: a, scenario: ../../evaluate/locales/train_a.yaml, role: train}
  - {name: logged, log: logged_log, role: validation}
