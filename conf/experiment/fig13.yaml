# @package _global_
# Fig. 13: without vs with the decision term of eq. (8) (Sec. 5.3.2); range +-0.3142 rad/s,
# time constraint, constant power (420 s).
defaults:
  - override /turn_rates: range
  - override /constraint: time
  - override /power: constant
  - override /sim: sixdof

experiment_name: fig13
plot: false
scenario:
  count: 30  # scenario 0 is the paper's (Sec. 5); 1-29 draw the entry (uavcover/scenarios.py)
turn_rates:
  bound_rad_s: 0.3142

hydra:
  output_subdir: null  # no per-job .hydra/ copy of the config (~23 ms a job): the row records the overrides and the run key
  sweep:
    dir: multirun/${experiment_name}/${now:%Y-%m-%d_%H-%M-%S}
  sweeper:
    params:
      tau: range(2,11)
      cost: no_decision,decision
