# @package _global_
# Beyond the paper: Figs. 14-15's maneuver-power claims (time vs energy constraint, range
# +-0.3142 rad/s, decision term, 6-DOF, tau = 2..10 s) rerun under power.law=airframe, where
# the battery pays the 1/10 Navion's own drag through the propeller (on the 6-DOF: the
# simulated thrust power). Two batteries (docs/reproduction.md, "Power: the paper's law and
# the airframe's"): 345.79 mAh, sized so that level flight on this airframe lasts the
# paper's 420 s (420 s x 29.609 W / (11.1 V x 3600 s/h x 0.9)), which keeps the paper's
# mission and changes only the shape of the turn penalty; and Table 1's 2200 mAh, which
# keeps this airframe aloft 2,672 s (44.5 min) in level flight.
defaults:
  - override /turn_rates: range
  - override /cost: decision
  - override /power: maneuver
  - override /sim: sixdof

experiment_name: airframe_power
plot: false
turn_rates:
  bound_rad_s: 0.3142
power:
  law: airframe

hydra:
  output_subdir: null  # no per-job .hydra/ copy of the config (~23 ms a job): the row records the overrides and the run key
  sweep:
    dir: multirun/${experiment_name}/${now:%Y-%m-%d_%H-%M-%S}
  sweeper:
    params:
      battery.capacity_mah: 345.79,2200
      tau: range(2,11)
      constraint: time,energy
