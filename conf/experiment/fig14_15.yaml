# @package _global_
# Figs. 14-15: time vs energy constraint with maneuver-dependent power (Sec. 5.3.3);
# range +-0.3142 rad/s, decision term. Fig. 15 is the time-constrained runs' duration.
defaults:
  - override /turn_rates: range
  - override /cost: decision
  - override /power: maneuver
  - override /sim: sixdof

experiment_name: fig14_15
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
      constraint: time,energy
