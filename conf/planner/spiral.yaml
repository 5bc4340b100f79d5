# Inward rings spaced by the footprint width, corners rounded to the minimum turn radius,
# as many rings as the budget allows with the leg to the exit (uavcover/planners/spiral.py).
# Its settings (planners.survey.SurveySettings): guidance_s, energy_margin.
kind: spiral
