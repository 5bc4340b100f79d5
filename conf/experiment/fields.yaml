# @package _global_
# Beyond the paper: the three planners (rhc, boustrophedon, spiral) on the 13 real field
# boundaries of examples/fields (ESA Fusion Competition parcels, CC BY 4.0; no-fly zones,
# entries and exits as examples/fields/README.md gives them), under the paper's battery.
# All on the 6-DOF, energy constraint, maneuver power, the paper's +-0.3142 rad/s bound
# (so every planner turns no tighter than 45 m), tau = 6 s for rhc with the heading-aware
# exit reserve routed round the zones (the paper's straight one ignores the turn home).
defaults:
  - override /turn_rates: range
  - override /cost: decision
  - override /constraint: energy
  - override /power: maneuver
  - override /sim: sixdof

experiment_name: fields
plot: false
export_paths: true  # figures/fields.py draws the best path per field: results/fields_paths.json
tau: 6.0
exit_reserve: dubins
export:
  files: true  # the flyable missions on real fields: each run's plan, waypoints, KML, GeoJSON
turn_rates:
  bound_rad_s: 0.3142

hydra:
  output_subdir: null  # no per-job .hydra/ copy of the config (~23 ms a job): the row records the overrides and the run key
  sweep:
    dir: multirun/${experiment_name}/${now:%Y-%m-%d_%H-%M-%S}
  sweeper:
    params:
      region: de_corn_turbine,de_oilseed_strip,de_rye_strip,de_wheat_diamond,de_wheat_pylons,za_barley_farmstead,za_canola_road,za_lucerne_fork,za_lucerne_kite,za_wheat_boomerang,za_wheat_comb,za_wheat_irregular,za_wheat_keyhole
      planner: rhc,boustrophedon,spiral
