"""Wind (``wind.py``, the 6-DOF's air-relative aerodynamics, the kinematic drift): the wind
triangle, zero wind reducing to calm air exactly, crabbing on a straight leg, seeded gusts,
and the planners' wind-aware pricing."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import compose_scenario, run_in_process

from uavcover.kinematics import TurnModel
from uavcover.mission import KinematicExecutor, run_mission
from uavcover.params import ParameterError, Wind
from uavcover.sixdof import SixDofAircraft
from uavcover.wind import WindField, air_heading, ground_course, ground_speed, path_time_s

V = 14.2405


class ZeroWind(WindField):
    """A wind field that is not marked calm but blows at exactly zero: the windy code paths
    with nothing in them."""

    @property
    def calm(self) -> bool:
        return False


# -- the wind triangle ----------------------------------------------------------------------
@pytest.mark.parametrize("course_deg", [0, 37, 90, 180, 250])
@pytest.mark.parametrize("wind", [(3.0, 0.0), (-2.0, 4.5), (0.0, -7.0)])
def test_crabbed_heading_makes_good_the_course_at_the_ground_speed(course_deg, wind):
    course = math.radians(course_deg)
    heading = air_heading(V, wind, course)
    gn = V * math.cos(heading) + wind[0]
    ge = V * math.sin(heading) + wind[1]
    assert math.atan2(ge, gn) == pytest.approx(math.remainder(course, 2 * math.pi), abs=1e-12)
    assert math.hypot(gn, ge) == pytest.approx(float(ground_speed(V, wind, course)), rel=1e-12)
    back = float(ground_course(V, wind, np.array([heading]))[0])
    assert math.remainder(back - course, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)


def test_a_round_trip_into_and_with_the_wind_takes_longer_than_in_calm_air():
    # d / (v - w) + d / (v + w) = 2 d v / (v^2 - w^2) > 2 d / v
    x, y = np.array([0.0, 1000.0, 0.0]), np.zeros(3)
    t = path_time_s(x, y, V, (5.0, 0.0))
    assert t[0] == pytest.approx(1000.0 / (V + 5.0))
    assert t[1] == pytest.approx(1000.0 / (V - 5.0))
    assert t.sum() == pytest.approx(2000.0 * V / (V**2 - 25.0))


def test_meteorological_convention_a_westerly_blows_east():
    wn, we = Wind(kind="steady", speed_m_s=5.0, from_deg=270.0).mean_ne_m_s
    assert wn == pytest.approx(0.0, abs=1e-12) and we == pytest.approx(5.0)


def test_a_turn_in_wind_is_the_calm_circle_carried_by_the_air_mass():
    omega, dt = 0.2, 0.1
    steps = int(round(2 * math.pi / omega / dt))
    calm = TurnModel(V)
    windy = calm.in_wind((2.0, -3.0))
    course = 0.4
    heading = air_heading(V, windy.wind_ne_m_s, course)
    xc, yc, _, _ = calm.propagate(0.0, 0.0, heading, omega, dt, steps)
    xw, yw, cw, _ = windy.propagate(0.0, 0.0, course, omega, dt, steps)
    t = dt * np.arange(1, steps + 1)
    assert np.allclose(xw - xc, 2.0 * t) and np.allclose(yw - yc, -3.0 * t)
    # the course handed out is the direction of the ground velocity
    step = np.arctan2(np.diff(yw), np.diff(xw))
    mid = 0.5 * (cw[1:] + cw[:-1])
    assert np.abs(np.angle(np.exp(1j * (step - mid)))).max() < 0.02


# -- zero wind is calm air, bit for bit ---------------------------------------------------------
def test_zero_wind_flies_the_calm_6dof_bit_for_bit():
    flights = []
    for wind in (None, ZeroWind()):
        aircraft = SixDofAircraft(V, tau_s=2.0)
        aircraft.start(10.0, 20.0, 0.7, wind)
        flights.append([aircraft.fly(w, 2.0, 0.1) for w in (0.3, -0.2, 0.0)])
    for calm, zero in zip(*flights, strict=True):
        for key in calm:
            assert np.array_equal(calm[key], zero[key]), key


def test_zero_wind_mission_is_the_calm_mission_bit_for_bit():
    calm = compose_scenario(["sim=kinematic", "tau=2", "mission.max_steps=8"])
    zero = compose_scenario(
        ["sim=kinematic", "tau=2", "mission.max_steps=8", "wind=steady", "wind.speed_m_s=0"]
    )
    a, b = run_mission(calm), run_mission(zero)
    for key in a.trajectory:
        assert np.array_equal(a.trajectory[key], b.trajectory[key]), key
    assert a.summary()["coverage_pct"] == b.summary()["coverage_pct"]


# -- steady wind: a straight leg crabs ----------------------------------------------------------
@pytest.mark.parametrize("from_deg", [270.0, 135.0])
def test_6dof_straight_leg_in_crosswind_holds_the_course_with_the_crab_angle(from_deg):
    wind = Wind(kind="steady", speed_m_s=5.0, from_deg=from_deg)
    field = WindField.build(wind, V, 121.92)
    course = 0.0  # north
    aircraft = SixDofAircraft(V, tau_s=2.0)
    aircraft.start(0.0, 0.0, course, field)
    flown = [aircraft.fly(0.0, 2.0, 0.1) for _ in range(20)]
    tr = {k: np.concatenate([f[k] for f in flown]) for k in flown[0]}
    late = np.arange(len(tr["t_s"])) >= 100  # after 10 s (t_s is per call)
    wn, we = wind.mean_ne_m_s
    # a straight ground track at the commanded course
    assert np.abs(np.angle(np.exp(1j * (tr["psi_rad"][late] - course)))).max() < math.radians(0.3)
    assert np.abs(tr["y_m"][late] - tr["y_m"][late][0]).max() < 1.0
    # the nose points into the wind by asin(crosswind / v)
    crab = math.asin(we / V)
    heading = tr["yaw_rad"][late] + tr["beta_rad"][late]
    assert np.abs(np.angle(np.exp(1j * (heading - (course - crab))))).max() < math.radians(0.5)
    assert (
        np.abs(tr["ground_speed_m_s"][late] - float(ground_speed(V, (wn, we), course))).max() < 0.2
    )
    assert np.abs(tr["airspeed_m_s"][late] - V).max() < 0.2
    assert np.allclose(tr["wind_n_m_s"], wn) and np.allclose(tr["wind_e_m_s"], we)


def test_kinematic_straight_leg_in_crosswind_moves_at_air_velocity_plus_wind():
    ex = KinematicExecutor(V)
    field = WindField((0.0, 4.0))
    ex.start(0.0, 0.0, 0.0, field)
    f = ex.fly(0.0, 10.0, 0.1)
    assert np.allclose(f["psi_rad"], 0.0, atol=1e-12)  # holds north over the ground
    assert np.allclose(f["y_m"], 0.0, atol=1e-9)
    assert np.allclose(np.diff(f["x_m"]), 0.1 * math.sqrt(V**2 - 16.0))
    assert np.allclose(f["ground_speed_m_s"], math.sqrt(V**2 - 16.0))


# -- turbulence: a seeded realisation -----------------------------------------------------------
def test_same_seed_same_trajectory_on_both_simulators():
    base = ["tau=2", "mission.max_steps=3", "wind=dryden", "wind.intensity=moderate"]
    for sim in ("kinematic", "sixdof"):
        runs = [
            run_mission(compose_scenario([*base, f"sim={sim}", f"wind.seed={seed}"]), executor(sim))
            for seed in (4, 4, 5)
        ]
        same, other = runs[0].trajectory, runs[2].trajectory
        for key in same:
            assert np.array_equal(same[key], runs[1].trajectory[key]), (sim, key)
        assert not np.array_equal(same["x_m"], other["x_m"]), sim
        assert np.std(same["wind_n_m_s"]) > 0.1  # the gusts blow


def executor(sim: str):
    return SixDofAircraft(V, tau_s=2.0) if sim == "sixdof" else None


def test_gusts_are_continuous_between_samples():
    field = WindField.build(Wind(kind="dryden", speed_m_s=3.0, intensity="severe"), V, 121.92)
    t = np.linspace(0.0, 5.0, 2001)
    w = field.at(t)
    assert np.abs(np.diff(w, axis=0)).max() < 0.5
    assert np.allclose(field.at(t[::7]), w[::7])  # the same realisation however it is asked


# -- planning in wind --------------------------------------------------------------------------
def test_wind_aware_rhc_prices_a_headwind_home_longer():
    def home_time(overrides):
        from uavcover.airspace import build_region
        from uavcover.coverage import CoverageMap
        from uavcover.footprint import footprint_of
        from uavcover.planners.rhc import RecedingHorizonPlanner

        sc = compose_scenario(["sim=kinematic", *overrides])
        planner = RecedingHorizonPlanner(sc, CoverageMap(build_region(sc), footprint_of(sc.sensor)))
        # 390 m north of the exit, heading for it: home is due south
        return planner.home((400.0, 783.36), math.pi, 0.0)[1]

    calm = home_time([])
    head = home_time(["wind=steady", "wind.speed_m_s=5", "wind.from_deg=180"])
    tail = home_time(["wind=steady", "wind.speed_m_s=5", "wind.from_deg=0"])
    unaware = home_time(
        ["wind=steady", "wind.speed_m_s=5", "wind.from_deg=180", "planner.wind_aware=false"]
    )
    assert head == pytest.approx(390.0 / (V - 5.0), rel=1e-6)
    assert tail == pytest.approx(390.0 / (V + 5.0), rel=1e-6)
    assert unaware == calm == pytest.approx(390.0 / V, rel=1e-6)


def test_wind_aware_survey_budget_prices_segments_at_their_ground_speed():
    from uavcover.planners.survey import Budget

    sc = compose_scenario(
        ["planner=boustrophedon", "wind=steady", "wind.speed_m_s=5", "wind.from_deg=0"]
    )
    budget = Budget(sc, 0.0)
    x, y, w = np.array([0.0, 100.0]), np.zeros(2), np.zeros(2)
    level = float(budget.power.power_w(1.0))
    assert budget.cost(x, y, w) == pytest.approx(level * 100.0 / (V - 5.0))  # into the wind
    assert budget.cost(x[::-1], y, w) == pytest.approx(level * 100.0 / (V + 5.0))


# -- what cannot be flown is said before take-off ----------------------------------------------
def test_wind_as_fast_as_the_aircraft_is_refused():
    with pytest.raises(ParameterError, match=r"wind.speed_m_s=15.*allowed: < 14.24"):
        compose_scenario(["wind=steady", "wind.speed_m_s=15"])


@pytest.mark.parametrize(
    "args, words",
    [
        (["wind=steady", "wind.speed_m_s=20"], ["wind.speed_m_s=20", "allowed: <"]),
        (["wind=dryden", "wind.intensity=storm"], ["wind.intensity", "light, moderate, severe"]),
        (["wind=steady", "wind.speed_m_s=-1"], ["wind.speed_m_s", ">= 0"]),
        (["wind=steady", "planner.wind_aware=maybe"], ["planner.wind_aware"]),
    ],
)
def test_bad_wind_input_is_one_line_and_exit_2(tmp_path, args, words):
    proc = run_in_process(["sim=kinematic", *args], cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    for w in words:
        assert w in lines[0], lines[0]
    assert not any(tmp_path.rglob("*.csv"))


# -- safety: wind-aware planners get home --------------------------------------------------------
@pytest.mark.parametrize("planner", ["rhc", "boustrophedon", "spiral"])
@pytest.mark.parametrize("from_deg", [0, 135, 270])
def test_wind_aware_planners_get_home_in_half_the_airspeed(planner, from_deg):
    sc = compose_scenario(
        [
            "sim=kinematic",
            f"planner={planner}",
            "exit_reserve=dubins",
            "wind=steady",
            f"wind.speed_m_s={0.5 * V:.4f}",
            f"wind.from_deg={from_deg}",
        ]
    )
    result = run_mission(sc)
    s = result.summary()
    assert s["reached_exit"], (s["end_reason"], s["exit_distance_m"])
    assert s["energy_left_j"] >= 0.0


def test_air_turn_rate_inverts_the_trochoid_and_its_tightest_circle_is_downwind():
    # a constant turn through the air in wind traces a trochoid over the ground; at every
    # point the air turn rate that follows its ground curvature is the turn rate flown
    from uavcover.wind import air_turn_rate, ground_turn_radius_m

    omega, dt, wind = 0.3142, 0.01, (-5.0, 3.0)
    steps = int(round(2 * math.pi / omega / dt))
    x, y, course, _ = TurnModel(V).in_wind(wind).propagate(0.0, 0.0, 0.3, omega, dt, steps)
    dx, dy = np.gradient(x, dt), np.gradient(y, dt)
    ddx, ddy = np.gradient(dx, dt), np.gradient(dy, dt)
    curvature = (dx * ddy - dy * ddx) / np.hypot(dx, dy) ** 3
    inner = slice(5, -5)
    rates = [
        air_turn_rate(k, V, wind, h) for k, h in zip(curvature[inner], course[inner], strict=True)
    ]
    assert np.allclose(rates, omega, rtol=2e-3)
    w = math.hypot(*wind)
    assert 1.0 / curvature.min() == pytest.approx(ground_turn_radius_m(V, w, omega), rel=2e-3)
    assert ground_turn_radius_m(V, 0.0, omega) == V / omega


def test_a_survey_leaves_the_follower_turn_authority_in_a_wind():
    """A wind-aware survey lays its turns out on the ground circle that a share of the bound
    (``WIND_TURN_AUTHORITY`` < 1) flies all the way round: the air turn rate its tightest
    turn asks for, with the wind behind, stays below the bound by that share. In calm air
    the turns are at the bound."""
    from uavcover.airspace import Airspace, build_region
    from uavcover.footprint import footprint_of
    from uavcover.planners.survey import WIND_TURN_AUTHORITY, PatternBuilder
    from uavcover.wind import air_turn_rate

    def builder(*overrides):
        sc = compose_scenario(
            ["planner=boustrophedon", "turn_rates.bound_rad_s=0.3142", *overrides]
        )
        return sc, PatternBuilder(sc, build_region(sc), Airspace.build(sc), footprint_of(sc.sensor))

    sc, calm = builder()
    assert calm.radius_m == pytest.approx(V / sc.omega_bound_rad_s)
    windy = ["wind=steady", "wind.speed_m_s=6", "wind.from_deg=90", "planner.wind_aware=true"]
    sc, b = builder(*windy)
    assert 0 < WIND_TURN_AUTHORITY < 1
    # with the wind behind (blowing from 90 deg towards 270 deg: course 270 deg) the air turn
    # rate that follows the circle is its largest
    wind_ne = sc.planning_wind_ne_m_s
    behind = math.atan2(wind_ne[1], wind_ne[0])
    asked = air_turn_rate(1.0 / b.radius_m, V, wind_ne, behind)
    assert asked == pytest.approx(WIND_TURN_AUTHORITY * sc.omega_bound_rad_s, rel=1e-9)
    assert asked < sc.omega_bound_rad_s
