"""6-DOF Navion model, trim, modes and autopilots: invariants and analytic cases."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from uavcover.sixdof import (
    G0_M_S2,
    OUTPUT_KEYS,
    NavionAirframe,
    SixDofAircraft,
    derivatives,
    isa_density,
    jacobians,
    modes,
    place_structured,
    rk4_step,
    simulate,
    split,
    trim_level,
)
from uavcover.sixdof.dynamics import X_D, X_P, X_Q, X_R, X_U, X_W, air_data

V = 14.2405  # mission speed [m/s]
H = 121.92  # mission altitude [m]


@pytest.fixture(scope="module")
def airframe() -> NavionAirframe:
    return NavionAirframe()


@pytest.fixture(scope="module")
def trim(airframe):
    return trim_level(airframe, V, H)


def test_default_airframe_is_the_geometric_tenth_scale_navion():
    small, full = NavionAirframe(), NavionAirframe.full_scale().scaled(0.1)
    for f in dataclasses.fields(NavionAirframe):
        a, b = getattr(small, f.name), getattr(full, f.name)
        if isinstance(a, float):
            assert a == pytest.approx(b, rel=1e-3, abs=1e-12), f.name


def test_isa_density_and_monotone():
    # rho0 (1 - L h / T0)^(g / (R L) - 1) at 400 ft is 1.2107 kg/m^3 (ISA).
    assert isa_density(H) == pytest.approx(1.2107, abs=5e-5)
    assert isa_density(0.0) == pytest.approx(1.225)
    assert isa_density(1000.0) < isa_density(H) < isa_density(0.0)


def test_python_entry_points_agree(airframe, trim):
    x, u = trim.state, trim.controls
    np.testing.assert_array_equal(
        derivatives(x, u, airframe), derivatives(x, u, airframe.to_array())
    )
    np.testing.assert_allclose(
        rk4_step(x, u, 0.01, airframe), simulate(x, u, 0.01, 0.01, airframe)[1]
    )


def test_trim_is_an_equilibrium_with_lift_equal_weight(airframe, trim):
    d = derivatives(trim.state, trim.controls, airframe)
    assert np.max(np.abs(d[[X_U, X_W, X_P, X_Q, X_R]])) < 1e-9
    assert abs(d[X_D]) < 1e-9  # level: no climb or sink
    speed, alpha, beta, n = air_data(trim.state, trim.controls, airframe)
    assert speed == pytest.approx(V) and beta == 0.0
    assert alpha == pytest.approx(trim.theta_rad)
    # Thrust balances drag and lift balances weight less the thrust's vertical share.
    assert n == pytest.approx(1.0 - trim.thrust_N * math.sin(alpha) / airframe.weight_N, abs=1e-9)
    assert 0.0 < trim.throttle < 1.0


def test_frozen_trim_holds_altitude_and_speed_for_60_s(airframe, trim):
    traj = simulate(trim.state, trim.controls, 60.0, 0.01, airframe)
    altitude = -traj[:, X_D]
    speed = np.linalg.norm(traj[:, 6:9], axis=1)
    assert np.max(np.abs(altitude - H)) < 0.5
    assert np.max(np.abs(speed - V)) < 0.1


def test_free_fall_without_aerodynamics_or_thrust():
    body = NavionAirframe().with_(aero_on=False, thrust_on=False)
    x0 = np.zeros(12)
    x0[X_D] = -1000.0
    x0[X_U] = 3.0  # a horizontal throw: x = u0 t
    t = 4.0
    traj = simulate(x0, np.array([0.0, 0.0, 0.0, 1.0]), t, 0.01, body)
    ts = np.arange(traj.shape[0]) * 0.01
    # RK4 integrates these polynomials exactly.
    np.testing.assert_allclose(-traj[:, X_D], 1000.0 - 0.5 * G0_M_S2 * ts**2, atol=1e-9)
    np.testing.assert_allclose(traj[:, X_W], G0_M_S2 * ts, atol=1e-9)
    np.testing.assert_allclose(traj[:, 0], 3.0 * ts, atol=1e-9)


def test_torque_free_rotation_conserves_energy_and_angular_momentum():
    body = NavionAirframe().with_(aero_on=False, thrust_on=False)
    j = np.diag([body.Ixx_kg_m2, body.Iyy_kg_m2, body.Izz_kg_m2])
    x0 = np.zeros(12)
    x0[X_D] = -1000.0
    x0[[X_P, X_Q, X_R]] = [2.0, 0.3, -1.0]
    traj = simulate(x0, np.zeros(4), 5.0, 0.001, body)
    w = traj[:, [X_P, X_Q, X_R]]
    energy = 0.5 * np.einsum("ij,jk,ik->i", w, j, w)
    momentum = np.linalg.norm(w @ j, axis=1)
    np.testing.assert_allclose(energy, energy[0], rtol=1e-8)
    np.testing.assert_allclose(momentum, momentum[0], rtol=1e-8)


def test_modes_are_the_classical_five_and_scale_with_froude_number():
    small = NavionAirframe()
    full = NavionAirframe.full_scale()
    k = 0.1
    m_small = {m.name: m for m in modes(small, trim_level(small, V, H))}
    m_full = {m.name: m for m in modes(full, trim_level(full, V / math.sqrt(k), H))}
    assert set(m_small) == {"short_period", "phugoid", "roll", "spiral", "dutch_roll"}
    for name in ("short_period", "phugoid", "roll", "dutch_roll"):
        assert m_small[name].eigenvalue.real < 0, name
    assert (
        m_small["short_period"].natural_frequency_rad_s > m_small["phugoid"].natural_frequency_rad_s
    )
    # Dynamic similarity (same density, same Froude number): time scales as sqrt(k).
    for name, m in m_small.items():
        assert m.eigenvalue == pytest.approx(m_full[name].eigenvalue / math.sqrt(k), rel=1e-4)


def test_longitudinal_and_lateral_decouple_at_level_trim(airframe, trim):
    a, b = jacobians(airframe, trim)
    lon = [X_U, X_W, X_Q, 4, X_D]
    lat = [7, X_P, X_R, 3, 5]
    assert np.max(np.abs(a[np.ix_(lon, lat)])) < 1e-6
    assert np.max(np.abs(a[np.ix_(lat, lon)])) < 1e-6
    sub = split(a, b)
    assert sub["lon"][0].shape == (5, 5) and sub["lat"][1].shape == (5, 2)


def test_structured_pole_placement_places_the_poles():
    rng = np.random.default_rng(1)
    a = rng.normal(size=(4, 4))
    b = rng.normal(size=4)
    c = rng.normal(size=(3, 4))
    poles = [complex(-1.0, 2.0), complex(-3.0)]
    k = place_structured(a, b, c, poles)
    eig = np.linalg.eigvals(a - np.outer(b, k @ c))
    for p in (-1 + 2j, -1 - 2j, -3):
        assert np.min(np.abs(eig - p)) < 1e-8


@pytest.fixture(scope="module")
def aircraft() -> SixDofAircraft:
    return SixDofAircraft(V, H, tau_s=6.0)


def test_designed_loops_are_stable_and_altitude_gains_depend_on_tau(aircraft):
    for poles in aircraft.design.closed_loop_poles.values():
        assert np.all(poles.real < 1e-9)
    fast = SixDofAircraft(V, H, tau_s=3.0).design
    slow = SixDofAircraft(V, H, tau_s=10.0).design
    assert fast.omega_alt_rad_s > slow.omega_alt_rad_s
    assert fast.ki_h > slow.ki_h and fast.k_theta == slow.k_theta


def test_fly_interface(aircraft):
    aircraft.start(10.0, 10.0, math.radians(45.0))
    out = aircraft.fly(0.1, 2.0, 0.1)
    assert set(out) == {*OUTPUT_KEYS, "omega_ref_rad_s"}
    assert all(v.shape == (20,) for v in out.values())
    np.testing.assert_allclose(out["t_s"], 0.1 * np.arange(1, 21))
    state = aircraft.state
    state[0] = 1e9  # a copy
    assert aircraft.state[0] == pytest.approx(out["x_m"][-1])
    assert aircraft.state[2] == pytest.approx(-out["z_m"][-1])
    with pytest.raises(ValueError):
        aircraft.fly(0.0, 2.0, 0.015)
    with pytest.raises(ValueError):
        SixDofAircraft(V, H).fly(0.0, 1.0, 0.1)  # not started


def test_heading_is_continuous_across_calls(aircraft):
    aircraft.start(0.0, 0.0, 3.0)
    psi = np.concatenate([aircraft.fly(0.5, 6.0, 0.1)["psi_rad"] for _ in range(4)])
    assert np.max(np.abs(np.diff(psi))) < 0.5  # unwrapped: no 2 pi jumps
    assert psi[-1] - 3.0 > 2 * math.pi  # more than a full circle


def test_straight_flight_follows_the_kinematic_model(aircraft):
    psi0 = math.radians(45.0)
    aircraft.start(10.0, 10.0, psi0)
    out = aircraft.fly(0.0, 10.0, 0.1)
    t = out["t_s"]
    assert np.max(np.abs(out["x_m"] - (10.0 + V * math.cos(psi0) * t))) < 0.05
    assert np.max(np.abs(out["y_m"] - (10.0 + V * math.sin(psi0) * t))) < 0.05
    assert np.max(np.abs(out["z_m"] - H)) < 0.01
    assert np.max(np.abs(out["load_factor"] - 1.0)) < 0.01


@pytest.mark.parametrize("omega", [0.3142, -0.2])
def test_constant_turn_rate_is_a_coordinated_level_turn(omega):
    aircraft = SixDofAircraft(V, H, tau_s=6.0)
    aircraft.start(0.0, 0.0, 0.0)
    out = aircraft.fly(omega, 15.0, 0.1)
    late = out["t_s"] > 10.0
    rate = np.gradient(out["psi_rad"], out["t_s"])[late]
    assert np.max(np.abs(rate - omega)) < 0.01 * abs(omega)
    bank = math.atan(omega * V / G0_M_S2)
    assert np.max(np.abs(out["phi_rad"][late] - bank)) < math.radians(2.0)
    assert np.max(np.abs(out["beta_rad"])) < math.radians(3.0)
    assert np.max(np.abs(out["load_factor"][late] - 1.0 / math.cos(bank))) < 0.02
    assert np.max(np.abs(out["z_m"] - H)) < 0.5
    assert np.max(np.abs(out["airspeed_m_s"] - V)) < 0.2
    # The path closes on a circle of radius v / omega (its centre fitted: the roll-in from
    # wings level shifts it).
    x, y = out["x_m"][late], out["y_m"][late]
    a = np.column_stack([2 * x, 2 * y, np.ones_like(x)])
    (cx, cy, c), *_ = np.linalg.lstsq(a, x**2 + y**2, rcond=None)
    r = np.hypot(x - cx, y - cy)
    radius = V / abs(omega)
    assert np.max(np.abs(r - radius)) < 0.01 * radius


def test_short_random_sequence_tracks_the_planner_prediction(aircraft):
    rng = np.random.default_rng(7)
    aircraft.start(10.0, 10.0, math.radians(45.0))
    tau, dt = 6.0, 0.1
    omega_now = 0.0
    for omega in rng.uniform(-0.3142, 0.3142, 10):
        s = aircraft.state
        x0, y0 = s[0], s[1]
        psi = aircraft.course_rad  # what fly() last returned as psi_rad
        # Eq. (5h)-(5i) from the flown state with the turn model's roll-in (the planner's).
        xp, yp, _, _ = aircraft.turn_model.propagate(x0, y0, psi, omega, dt, 60, omega_now)
        out = aircraft.fly(omega, tau, dt)
        omega_now = out["omega_ref_rad_s"][-1]
        err = math.hypot(out["x_m"][-1] - xp[-1], out["y_m"][-1] - yp[-1])
        assert err < 0.01 * V * tau
        assert np.max(np.abs(out["z_m"] - H)) < 3.0
        assert np.max(np.abs(out["airspeed_m_s"] - V)) < 0.5
