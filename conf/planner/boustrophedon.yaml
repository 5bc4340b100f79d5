# Lawnmower lanes in cells, each flown back and forth, the cells ordered from the entry to
# the exit, as much as the budget pays for (uavcover/planners/boustrophedon.py, lanes.py).
# Its settings (planners.survey.SurveySettings): sweep_angle_deg (null = the direction that
# covers the most under the budget), side_overlap_pct [%], min_lane_m [m], guidance_s [s],
# energy_margin [-].
kind: boustrophedon
sweep_angle_deg: null
