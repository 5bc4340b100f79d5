# @package _global_
# Fig. 12: discrete set vs range of turn rates (Sec. 5.3.1), without the decision term,
# time constraint, constant power (420 s). Range at the paper's +-0.3142 rad/s, and at
# eq. (3)'s +-0.770 rad/s (bound null) as an extra series; the discrete set ignores the
# bound, so its two copies are one cached run and one CSV row.
defaults:
  - override /cost: no_decision
  - override /constraint: time
  - override /power: constant
  - override /sim: sixdof

experiment_name: fig12
plot: false
scenario:
  count: 30  # scenario 0 is the paper's (Sec. 5); 1-29 draw the entry (uavcover/scenarios.py)

hydra:
  output_subdir: null  # no per-job .hydra/ copy of the config (~23 ms a job): the row records the overrides and the run key
  sweep:
    dir: multirun/${experiment_name}/${now:%Y-%m-%d_%H-%M-%S}
  sweeper:
    params:
      # bound first, tau last (fastest): the discrete set's second copy comes 18 jobs after
      # the first, by when it is cached, instead of beside it, where one worker would wait
      # on the run's lock while the other flies it
      turn_rates.bound_rad_s: 0.3142,null
      turn_rates: discrete,range
      tau: range(2,11)
