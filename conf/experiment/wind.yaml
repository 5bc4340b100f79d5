# @package _global_
# Beyond the paper: who wins where in wind. Every planner (rhc, boustrophedon, spiral), each
# wind-aware and not (planner.wind_aware), in a mean wind of 0, 2, 4 and 6 m/s (up to 42 %
# of the airspeed) from 8 directions, with Dryden turbulence (MIL-F-8785C, light and
# moderate, two seeds each), on the paper's square and two shipped fields (an irregular one
# and one with pylons marked no-fly). All on the 6-DOF, energy constraint, maneuver power,
# the paper's +-0.3142 rad/s bound, tau = 6 s for rhc with the heading-aware exit reserve
# routed round the zones (the paper's straight one does not get home even in calm air).
# 2,304 runs: `make reproduce-wind` (its wall time is in the README).
defaults:
  - override /turn_rates: range
  - override /cost: decision
  - override /constraint: energy
  - override /power: maneuver
  - override /sim: sixdof
  - override /wind: dryden

experiment_name: wind
plot: false
tau: 6.0
exit_reserve: dubins
turn_rates:
  bound_rad_s: 0.3142

hydra:
  output_subdir: null  # no per-job .hydra/ copy of the config (~23 ms a job): the row records the overrides and the run key
  sweep:
    dir: multirun/${experiment_name}/${now:%Y-%m-%d_%H-%M-%S}
  sweeper:
    params:
      region: paper_square,de_wheat_pylons,za_wheat_irregular
      planner: rhc,boustrophedon,spiral
      planner.wind_aware: true,false
      wind.speed_m_s: 0,2,4,6
      wind.from_deg: 0,45,90,135,180,225,270,315
      wind.intensity: light,moderate
      wind.seed: 0,1
