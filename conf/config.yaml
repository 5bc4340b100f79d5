# uavcover: one mission of the paper's planner (Gramajo & Shankar 2017, Section 5).
# Numbers default from uavcover/params.py (the schema); this file picks the options.
# `uavcover --help` describes the command, its groups and examples and lists every key with
# its unit (conf/hydra/help/uavcover.yaml); `uavcover --cfg job` prints every key with its
# value, unit and meaning as comments (both from the docstrings of uavcover/config.py).
defaults:
  - schema
  - turn_rates: range
  - cost: decision
  - constraint: energy
  - power: maneuver
  - sim: sixdof
  - sensor: disk
  - wind: calm
  - planner: rhc
  - _self_
  - experiment: null  # a sweep of conf/experiment/, e.g. uavcover -m experiment=fig12
  # every -m sweep: uavcover's sweeper (the basic one's cartesian product, every job
  # validated up front, a dead worker's job retried, the table and summary at the end) on
  # Hydra's joblib launcher, one worker per core (hydra.launcher.n_jobs=-1)
  - override hydra/sweeper: uavcover
  - override hydra/launcher: joblib
  - override hydra/help: uavcover

hydra:
  job:
    name: uavcover
    chdir: false
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}
