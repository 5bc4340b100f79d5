# The paper's footprint: a disc of radius sensor.radius_m (r = 50 m, Table 1) under the
# vehicle, whatever its heading; survey lanes 2 r (1 - planner.side_overlap_pct / 100) apart.
kind: disk
