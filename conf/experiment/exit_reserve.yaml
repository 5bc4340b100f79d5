# @package _global_
# Beyond the paper: the exit reserve of eqs. (9)-(12). The paper's "direct path" (straight
# line to the exit) against a heading-aware Dubins reserve (turn at the rate bound, then
# straight), with Fig. 14's energy formulation: range +-0.3142 rad/s, decision term,
# maneuver power, 6-DOF. The straight-reserve runs are Fig. 14's and come from the cache.
defaults:
  - override /turn_rates: range
  - override /cost: decision
  - override /constraint: energy
  - override /power: maneuver
  - override /sim: sixdof

experiment_name: exit_reserve
plot: false
turn_rates:
  bound_rad_s: 0.3142

hydra:
  output_subdir: null  # no per-job .hydra/ copy of the config (~23 ms a job): the row records the overrides and the run key
  sweep:
    dir: multirun/${experiment_name}/${now:%Y-%m-%d_%H-%M-%S}
  sweeper:
    params:
      exit_reserve: straight,dubins
      tau: range(2,11)
