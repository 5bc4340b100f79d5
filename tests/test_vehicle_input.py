"""A vehicle the 6-DOF cannot trim or design autopilots for: one line with the range, exit 2."""

import re

import pytest
from conftest import run_in_process

from uavcover.flyable import envelope_error, flyable_interval, sixdof_flies
from uavcover.params import ParameterError, Vehicle
from uavcover.sixdof import NavionAirframe

RANGE = re.compile(r"(\d+\.\d)-(\d+\.\d) m/s")


def test_flyable_interval_finds_the_edges_of_an_analytic_set():
    low, high = flyable_interval(lambda x: 3.0 <= x <= 7.0, 20.0, 1.0, 50.0, halvings=20)
    assert low == pytest.approx(3.0, rel=1e-5) and high == pytest.approx(7.0, rel=1e-5)
    assert 3.0 <= low and high <= 7.0  # the ends returned are good points
    assert flyable_interval(lambda x: False, 5.0, 1.0, 50.0) is None
    # two runs: the one nearer the value
    two = flyable_interval(lambda x: 2 <= x <= 3 or 10 <= x <= 12, 9.0, 1.0, 50.0, halvings=20)
    assert two == pytest.approx((10.0, 12.0), rel=1e-5)


def test_the_default_vehicle_flies_and_the_range_holds_it():
    v = Vehicle()
    airframe = NavionAirframe.from_vehicle(v)
    assert sixdof_flies(airframe, v.speed_m_s, 121.92, 6.0)
    message = str(envelope_error(Vehicle(speed_m_s=30.0), airframe, 121.92, 6.0, ValueError()))
    low, high = (float(x) for x in RANGE.search(message).groups())
    assert low < v.speed_m_s < high < 30.0
    # the printed ends fly, and a little beyond them does not
    assert sixdof_flies(airframe, low, 121.92, 6.0) and sixdof_flies(airframe, high, 121.92, 6.0)
    assert not sixdof_flies(airframe, high + 0.3, 121.92, 6.0)
    assert not sixdof_flies(airframe, low - 0.3, 121.92, 6.0)


def test_an_untrimmable_mass_names_vehicle_mass_kg():
    v = Vehicle(mass_kg=0.1)
    error = envelope_error(v, NavionAirframe.from_vehicle(v), 121.92, 6.0, ValueError())
    assert isinstance(error, ParameterError)
    assert str(error).startswith("vehicle.mass_kg=0.1:")
    assert re.search(r"at [0-9.]+-[0-9.]+ kg", str(error))


@pytest.mark.parametrize(
    "speed",
    ["30", pytest.param("5", marks=pytest.mark.slow), pytest.param("90", marks=pytest.mark.slow)],
)  # each ~8 s (a bisection over the trim envelope); the fast run keeps one side of the range;
# above 100 m/s the airspeed is refused before trim (tests/test_bad_input.py)
def test_untrimmable_speed_exits_2_in_one_line_with_the_range(tmp_path, speed):
    proc = run_in_process([f"vehicle.speed_m_s={speed}", "hydra.run.dir=run"], tmp_path)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert f"vehicle.speed_m_s={speed}:" in lines[0]
    low, high = (float(x) for x in RANGE.search(lines[0]).groups())
    assert low < 14.2405 < high and not low <= float(speed) <= high
    assert list(tmp_path.iterdir()) == []


def test_the_low_end_of_the_range_is_the_stall_speed_of_a_turn_at_n_max():
    # n_max W = 1/2 rho v^2 S (CL0 + CL_alpha alpha_stall): below it a turn at n_max stalls
    from uavcover.sixdof.atmosphere import isa_density

    v = Vehicle()
    airframe = NavionAirframe.from_vehicle(v)
    cl_stall = airframe.CL0 + airframe.CL_alpha * airframe.alpha_stall_rad
    v_stall = (
        2 * v.n_max * airframe.weight_N / (isa_density(121.92) * v.wing_area_m2 * cl_stall)
    ) ** 0.5
    message = str(envelope_error(Vehicle(speed_m_s=5.0), airframe, 121.92, 6.0, ValueError()))
    low, _ = (float(x) for x in RANGE.search(message).groups())
    assert low == pytest.approx(v_stall, abs=0.15)
    assert not sixdof_flies(airframe, 0.98 * v_stall, 121.92, 6.0)
