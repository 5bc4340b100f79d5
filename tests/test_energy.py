"""Power and energy, eqs. (6c)-(6d), (13)-(15): the paper's laws and the airframe's drag."""

import dataclasses
import math

import numpy as np
import pytest

from uavcover.energy import PowerModel, aero_power_w, drain, polar_induced_ratio
from uavcover.params import PAPER_LEVEL_POWER_W, Battery, Vehicle

LAWS = ("simplified", "polar", "airframe")


def test_usable_energy_of_table1():
    assert Battery().usable_energy_j == pytest.approx(2.2 * 11.1 * 3600 * 0.9)


@pytest.mark.parametrize("law", ["simplified", "polar"])
def test_level_flight_lasts_420_s(law):
    model = PowerModel.build(Vehicle(), Battery(), "maneuver", law)
    dt = 0.1
    left, fits = drain(Battery().usable_energy_j, np.full(5000, model.power_w(1.0)), dt)
    assert fits * dt == pytest.approx(420.0, abs=dt)
    assert left.min() >= 0.0


def test_simplified_law_ratio_is_1_plus_3n2_over_4():
    model = PowerModel.build(Vehicle(), Battery(), "maneuver", "simplified")
    assert model.power_w(1.5) / model.power_w(1.0) == pytest.approx((1 + 3 * 1.5**2) / 4)


def test_polar_ratio_matches_eq14_first_line():
    v = Vehicle()
    model = PowerModel.build(v, Battery(), "maneuver", "polar")
    expected = aero_power_w(v, 1.5, "polar") / aero_power_w(v, 1.0, "polar")
    assert model.power_w(1.5) / model.power_w(1.0) == pytest.approx(expected)
    assert expected == pytest.approx(1.33, abs=0.01)  # docs/reproduction.md, reading 3
    assert 0.0 < polar_induced_ratio(v) < 3.0


@pytest.mark.parametrize("law", LAWS)
def test_constant_power_ignores_the_maneuver(law):
    model = PowerModel.build(Vehicle(), Battery(), "constant", law)
    level = PowerModel.build(Vehicle(), Battery(), "maneuver", law).power_w(1.0)
    assert np.allclose(model.power_w(np.array([1.0, 1.2, 1.5])), level)
    flight = {"load_factor": np.array([1.0, 1.4]), "thrust_n": np.array([2.0, 2.5])}
    flight["airspeed_m_s"] = np.array([14.0, 14.5])
    assert np.allclose(model.flight_power_w(flight), level)


def test_power_grows_with_load_factor():
    model = PowerModel.build(Vehicle(), Battery(), "maneuver", "simplified")
    p = model.power_w(np.linspace(1.0, 1.5, 11))
    assert np.all(np.diff(p) > 0)


def test_drain_never_goes_negative_and_stops_at_empty():
    left, fits = drain(10.0, np.array([4.0, 4.0, 4.0]), 1.0)
    assert fits == 2 and list(left) == [6.0, 2.0]


def test_default_level_power_is_the_papers_188_383_w():
    """Table 1's battery and Sec. 5.3.3's 420 s, derived once: every paper figure unchanged."""
    assert PAPER_LEVEL_POWER_W == pytest.approx(2.2 * 11.1 * 3600 * 0.9 / 420, rel=1e-12)
    assert Vehicle().level_power_w == PAPER_LEVEL_POWER_W
    assert PAPER_LEVEL_POWER_W == pytest.approx(188.383, abs=5e-4)
    for law in ("simplified", "polar"):
        model = PowerModel.build(Vehicle(), Battery(), "maneuver", law)
        assert model.level_endurance_s(Battery()) == pytest.approx(420.0, rel=1e-12)


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize(
    "field, factor", [("capacity_mah", 2.0), ("voltage_v", 2.0), ("motor_efficiency", 0.5)]
)
def test_battery_sets_endurance_in_proportion(law, field, factor):
    base = Battery()
    bigger = dataclasses.replace(base, **{field: getattr(base, field) * factor})
    model = PowerModel.build(Vehicle(), bigger, "maneuver", law)
    assert model.power_w(1.0) == pytest.approx(
        PowerModel.build(Vehicle(), base, "maneuver", law).power_w(1.0)
    )  # the power is the vehicle's, whatever the battery
    assert model.level_endurance_s(bigger) == pytest.approx(
        factor * model.level_endurance_s(base), rel=1e-12
    )
    dt = 0.1
    level = float(model.power_w(1.0))
    steps = int(2.5 * model.level_endurance_s(bigger) / dt)
    _, fits = drain(bigger.usable_energy_j, np.full(steps, level), dt)
    assert fits * dt == pytest.approx(factor * model.level_endurance_s(base), abs=dt)


def _airframe_trim(vehicle=None):
    from uavcover.sixdof import NavionAirframe
    from uavcover.sixdof.trim import trim_level

    vehicle = vehicle or Vehicle()
    airframe = NavionAirframe.from_vehicle(vehicle)
    return airframe, trim_level(airframe, vehicle.speed_m_s, 121.92)


def test_polar_matches_nelson_at_the_reference_condition():
    """C_D(CL0) = CD0 and dC_D/dalpha = CD_alpha there; K = 1 / (pi AR e)."""
    from uavcover.sixdof import NavionAirframe

    af = NavionAirframe()
    assert af.induced_drag_factor == pytest.approx(1 / (math.pi * 1.018**2 / 0.1709 * 1.0))
    assert af.drag_coefficient(af.CL0) == pytest.approx(af.CD0, rel=1e-12)
    h = 1e-6
    slope = (
        af.drag_coefficient(af.CL0 + af.CL_alpha * h)
        - af.drag_coefficient(af.CL0 - af.CL_alpha * h)
    ) / (2 * h)
    assert slope == pytest.approx(af.CD_alpha, rel=1e-6)
    assert af.cd_min < af.CD0 and af.cl_min_drag < af.CL0
    assert af.drag_coefficient(af.cl_min_drag) == pytest.approx(af.cd_min)


def test_the_sixdof_trims_on_the_same_polar():
    """Level trim: T cos(alpha) = D = q S C_D(C_L), with L = W - T sin(alpha)."""
    from uavcover.sixdof import isa_density

    af, trim = _airframe_trim()
    q_s = 0.5 * isa_density(121.92) * trim.speed_m_s**2 * af.wing_area_m2
    a, t = trim.alpha_rad, trim.thrust_N
    cl = (af.weight_N - t * math.sin(a)) / q_s
    assert t * math.cos(a) == pytest.approx(q_s * af.drag_coefficient(cl), rel=1e-9)


def test_airframe_level_power_is_the_trimmed_thrust_power_over_the_efficiencies():
    """Within 1 %: the law puts all the lift on the wing (C_L = W / q S) and the drag along the
    thrust; in trim the thrust carries T sin(alpha) = 0.4 % of the weight (0.4 % less
    induced drag) and T = D / cos(alpha) (+0.08 %). Measured: 0.29 %."""
    v, battery = Vehicle(), Battery()
    _, trim = _airframe_trim(v)
    model = PowerModel.build(v, battery, "maneuver", "airframe")
    thrust_power = trim.thrust_N * v.speed_m_s
    eta_p, eta_m = v.propeller_efficiency, battery.motor_efficiency
    assert model.battery_power_w(1.0) == pytest.approx(thrust_power / (eta_p * eta_m), rel=0.01)
    assert model.power_w(1.0) == pytest.approx(thrust_power / eta_p, rel=0.01)
    # the ledger is E_total, net of the motor: the same endurance either way
    assert battery.stored_energy_j / model.battery_power_w(1.0) == pytest.approx(
        model.level_endurance_s(battery)
    )


def test_airframe_law_by_hand():
    v = Vehicle()
    q_s = 0.5 * 1.2107 * 14.2405**2 * 0.1709
    cl = 1.247 * 9.80665 / q_s
    k = 1 / (math.pi * 1.018**2 / 0.1709)
    cl_mind = 0.41 - 0.33 / (2 * k * 4.44)
    cd = 0.05 - k * (0.41 - cl_mind) ** 2 + k * (cl - cl_mind) ** 2
    model = PowerModel.build(v, Battery(), "maneuver", "airframe")
    assert model.power_w(1.0) == pytest.approx(14.2405 * q_s * cd / 0.65, rel=1e-9)
    assert model.power_w(1.0) == pytest.approx(29.6, abs=0.1)  # vs the paper's 188.4 W


def test_airframe_turns_cost_more_but_less_than_the_simplified_law_says():
    af = PowerModel.build(Vehicle(), Battery(), "maneuver", "airframe")
    simple = PowerModel.build(Vehicle(), Battery(), "maneuver", "simplified")
    p = af.power_w(np.linspace(1.0, 1.5, 11))
    assert np.all(np.diff(p) > 0)
    ratio = af.power_w(1.5) / af.power_w(1.0)
    assert 1.0 < ratio < simple.power_w(1.5) / simple.power_w(1.0)
    assert ratio == pytest.approx(1.488, abs=0.005)


def test_airframe_endurance_follows_speed_and_mass():
    """Above the minimum-power speed (the default is) flying faster costs more; a heavier
    aircraft needs more lift, so more induced drag; a bigger wing at the same weight less."""

    def endurance(**vehicle):
        v = Vehicle(**vehicle)
        return PowerModel.build(v, Battery(), "maneuver", "airframe").level_endurance_s(Battery())

    base = endurance()
    assert endurance(speed_m_s=20.0) < base
    assert endurance(speed_m_s=25.0) < endurance(speed_m_s=20.0)
    assert endurance(mass_kg=2.0) < base < endurance(mass_kg=1.0)
    assert endurance(propeller_efficiency=0.8) == pytest.approx(base * 0.8 / 0.65)
    # the paper's battery keeps the 1/10 Navion aloft about 44.5 minutes
    assert base == pytest.approx(2672, abs=5)
    # the simplified law does not see the airframe: same power at any speed or mass
    simple = PowerModel.build(
        Vehicle(speed_m_s=20.0, mass_kg=2.0), Battery(), "maneuver", "simplified"
    )
    assert simple.power_w(1.0) == PAPER_LEVEL_POWER_W


def test_flight_power_integrates_thrust_on_the_sixdof_and_the_polar_on_the_3dof():
    model = PowerModel.build(Vehicle(), Battery(), "maneuver", "airframe")
    n = np.array([1.0, 1.2, 1.5])
    assert np.allclose(model.flight_power_w({"load_factor": n}), model.power_w(n))
    sixdof = {"load_factor": n, "thrust_n": np.array([1.3, 1.6, 2.0])}
    sixdof["airspeed_m_s"] = np.array([14.2, 14.3, 14.1])
    expected = sixdof["thrust_n"] * sixdof["airspeed_m_s"] / Vehicle().propeller_efficiency
    assert np.allclose(model.flight_power_w(sixdof), expected)
    simple = PowerModel.build(Vehicle(), Battery(), "maneuver", "simplified")
    assert np.allclose(simple.flight_power_w(sixdof), simple.power_w(n))  # thrust unused


def test_default_vehicle_is_the_default_sixdof_airframe():
    from uavcover.sixdof import NavionAirframe

    assert NavionAirframe.from_vehicle(Vehicle()) == NavionAirframe()
    heavy = NavionAirframe.from_vehicle(Vehicle(mass_kg=2.494, wing_area_m2=0.3418))
    assert heavy.mass_kg == 2.494 and heavy.max_thrust_N == pytest.approx(5.4)
    assert heavy.Iyy_kg_m2 == pytest.approx(NavionAirframe().Iyy_kg_m2 * 4)
    assert heavy.chord_m == pytest.approx(0.348)


def test_sixdof_straight_flight_draws_the_airframe_level_power():
    from uavcover.sixdof import SixDofAircraft

    v = Vehicle()
    model = PowerModel.build(v, Battery(), "maneuver", "airframe")
    aircraft = SixDofAircraft(v.speed_m_s)
    aircraft.start(0.0, 0.0, 0.0)
    flight = aircraft.fly(0.0, 10.0, 0.1)
    drawn = model.flight_power_w(flight)
    assert drawn.mean() == pytest.approx(float(model.power_w(1.0)), rel=0.01)
