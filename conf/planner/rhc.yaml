# The paper's receding-horizon planner (Secs. 2-3), uavcover/planners/rhc.py. Its settings
# are the top-level keys (tau, turn_rates, cost, optimizer, exit_reserve, ...); the
# planner.* keys of the schema are the survey patterns' and it ignores them.
kind: rhc
