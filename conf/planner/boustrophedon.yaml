# Lawnmower lanes spaced by the footprint width, Dubins turns at the minimum turn radius,
# as many lanes as the budget allows with the leg to the exit (uavcover/planners/
# boustrophedon.py). Its settings (planners.survey.SurveySettings): sweep_angle_deg (null =
# the direction with the fewest lanes), guidance_s, energy_margin.
kind: boustrophedon
sweep_angle_deg: null
