# A steady, uniform wind of wind.speed_m_s from wind.from_deg (clockwise from north, where
# it blows from: 270 is a westerly). The aircraft flies through the air mass at its airspeed;
# over the ground it moves at air velocity + wind. Example: wind.speed_m_s=5 wind.from_deg=270
kind: steady
speed_m_s: 5.0
from_deg: 270.0
