# @package _global_
# Beyond the paper: its planner (rhc) against the survey patterns pilots fly today
# (boustrophedon, spiral) under the same battery, on the paper's square and three shipped
# example regions (a 2:1 rectangle, a non-convex L, a field with a pond and a no-fly zone).
# All on the 6-DOF, energy constraint, maneuver power, the paper's +-0.3142 rad/s bound
# (so every planner turns no tighter than 45 m), tau = 6 s for rhc.
defaults:
  - override /turn_rates: range
  - override /cost: decision
  - override /constraint: energy
  - override /power: maneuver
  - override /sim: sixdof

experiment_name: baselines
plot: false
export_paths: true  # figures/baselines.py draws every path: results/baselines_paths.json
tau: 6.0
turn_rates:
  bound_rad_s: 0.3142

hydra:
  output_subdir: null  # no per-job .hydra/ copy of the config (~23 ms a job): the row records the overrides and the run key
  sweep:
    dir: multirun/${experiment_name}/${now:%Y-%m-%d_%H-%M-%S}
  sweeper:
    params:
      region: paper_square,rectangle_2to1,l_shape,field_no_fly
      planner: rhc,boustrophedon,spiral
