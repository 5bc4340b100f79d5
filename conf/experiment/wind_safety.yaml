# @package _global_
# Beyond the paper: the safety check in wind. Every planner, wind-aware, in a steady wind of
# half the airspeed (7.12 m/s) from 8 directions, on the paper's square and the 13 shipped
# fields: each must end within the capture radius of the exit with energy left >= 0 (or be
# refused before take-off). Settings as the wind experiment's; 336 runs, in
# `make reproduce-wind`.
defaults:
  - override /turn_rates: range
  - override /cost: decision
  - override /constraint: energy
  - override /power: maneuver
  - override /sim: sixdof
  - override /wind: steady

experiment_name: wind_safety
plot: false
tau: 6.0
exit_reserve: dubins
turn_rates:
  bound_rad_s: 0.3142
planner:
  wind_aware: true
wind:
  speed_m_s: 7.12

hydra:
  output_subdir: null  # no per-job .hydra/ copy of the config (~23 ms a job): the row records the overrides and the run key
  sweep:
    dir: multirun/${experiment_name}/${now:%Y-%m-%d_%H-%M-%S}
  sweeper:
    params:
      region: paper_square,de_corn_turbine,de_oilseed_strip,de_rye_strip,de_wheat_diamond,de_wheat_pylons,za_barley_farmstead,za_canola_road,za_lucerne_fork,za_lucerne_kite,za_wheat_boomerang,za_wheat_comb,za_wheat_irregular,za_wheat_keyhole
      planner: rhc,boustrophedon,spiral
      wind.from_deg: 0,45,90,135,180,225,270,315
