# The steady wind plus Dryden turbulence (MIL-F-8785C, low altitude, at sim.altitude_m):
# a seeded, reproducible realisation (wind.seed) of light, moderate or severe intensity
# (wind.intensity; W20 = 15, 30, 45 kt). Example: wind.intensity=moderate wind.seed=3
kind: dryden
speed_m_s: 5.0
from_deg: 270.0
intensity: light
seed: 0
