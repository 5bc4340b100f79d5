# Inward rings spaced by the footprint width less the side overlap, corners rounded to the
# minimum turn radius, holes flown over, lanes over the core the rings leave, as much as
# the budget allows with the leg to the exit (uavcover/planners/spiral.py).
# Its settings (planners.survey.SurveySettings): side_overlap_pct [%], min_lane_m [m],
# guidance_s [s], energy_margin [-].
kind: spiral
