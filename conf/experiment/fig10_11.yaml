# @package _global_
# Figs. 10-11: one mission planned on the 3-DOF and flown on the 6-DOF, swept over tau;
# the tau = 6 s run of scenario 0 is the paper's example (Fig. 10 paths and coverage, Fig. 11
# tracking); the other 29 scenarios make Fig. 11's claim a statistic (experiments/report.py).
# Energy constraint, decision term, range +-0.3142 rad/s, maneuver power (Sec. 5.2).
defaults:
  - override /turn_rates: range
  - override /cost: decision
  - override /constraint: energy
  - override /power: maneuver
  - override /sim: sixdof

experiment_name: fig10_11
export_trajectory_tau_s: 6.0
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
