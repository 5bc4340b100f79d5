"""Dryden turbulence (uavcover.dryden): the low-altitude formulas, the exact discretisation,
the statistics of a long realisation against theory, and reproducibility."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from uavcover.dryden import (
    BLOCK,
    FT_M,
    INTENSITIES,
    KNOT_M_S,
    W20_M_S,
    DrydenTurbulence,
    _discrete_model,
    low_altitude_scales,
    low_altitude_sigmas,
)

ALTITUDE_M = 121.92  # 400 ft
AIRSPEED_M_S = 14.24
# the discretisation is exact at any dt, so a coarse one spans many length scales cheaply:
# 1e6 samples at 0.5 s are 7.1e6 m of frozen field, ~26 000 L_u and ~58 000 L_w
STAT_DT_S = 0.5
STAT_N = 1_000_000
STAT_SEED = 0  # seeds 0-99: worst error 5.2 % of the 10 % allowed (rho_v(L_v)), sd <= 2.1 %


def _theory_rho(component: int, xi_m: np.ndarray | float, length_m: float):
    """Normalised autocorrelation R(xi) / sigma^2 of the Dryden model."""
    x = np.asarray(xi_m, dtype=float) / length_m
    return np.exp(-x) if component == 0 else (1.0 - 0.5 * x) * np.exp(-x)


def _autocov(y: np.ndarray, max_lag: int) -> np.ndarray:
    """Sample autocovariance of a zero-mean series at lags 0..max_lag (FFT, unbiased)."""
    n = len(y)
    f = np.fft.rfft(y, 2 * n)
    r = np.fft.irfft(f * np.conj(f), 2 * n)[: max_lag + 1]
    return r / (n - np.arange(max_lag + 1))


@pytest.fixture(scope="module")
def long_run() -> tuple[DrydenTurbulence, np.ndarray]:
    turb = DrydenTurbulence.at_altitude(
        ALTITUDE_M, "moderate", AIRSPEED_M_S, dt_s=STAT_DT_S, seed=STAT_SEED
    )
    return turb, turb.series(STAT_N)


# --- the low-altitude formulas -------------------------------------------------------------


def test_constants():
    assert KNOT_M_S == 0.514444 and FT_M == 0.3048
    assert INTENSITIES == ("light", "moderate", "severe")
    for name, knots in zip(INTENSITIES, (15.0, 30.0, 45.0), strict=True):
        assert W20_M_S[name] == pytest.approx(knots * 0.514444, rel=1e-15)


def test_scales_and_sigmas_at_400_ft():
    h_ft = 400.0
    l_u = h_ft / (0.177 + 0.000823 * h_ft) ** 1.2 * 0.3048
    assert low_altitude_scales(ALTITUDE_M) == pytest.approx((l_u, l_u, 121.92), rel=1e-12)
    sigma_w = 0.1 * 15.0 * 0.514444
    sigma_u = sigma_w / (0.177 + 0.000823 * h_ft) ** 0.4
    assert low_altitude_sigmas(ALTITUDE_M, "light") == pytest.approx(
        (sigma_u, sigma_u, sigma_w), rel=1e-12
    )
    light, moderate, severe = (np.array(low_altitude_sigmas(ALTITUDE_M, i)) for i in INTENSITIES)
    assert np.all(severe > moderate) and np.all(moderate > light)
    assert np.allclose(moderate, 2 * light) and np.allclose(severe, 3 * light)


def test_altitude_is_clipped_to_the_low_altitude_range():
    assert low_altitude_scales(0.0) == low_altitude_scales(10 * FT_M)
    assert low_altitude_scales(5000.0) == low_altitude_scales(1000 * FT_M)
    # at 1000 ft the denominators are 1: L_u = L_v = L_w = h, sigma_u = sigma_v = sigma_w
    assert low_altitude_scales(1000 * FT_M) == pytest.approx((304.8,) * 3, rel=1e-12)
    sig = low_altitude_sigmas(2000.0, "severe")
    assert sig == pytest.approx((4.5 * KNOT_M_S,) * 3, rel=1e-12)


def test_bad_intensity_and_altitude():
    with pytest.raises(ValueError, match="light, moderate, severe"):
        low_altitude_sigmas(ALTITUDE_M, "extreme")
    with pytest.raises(ValueError, match="finite"):
        low_altitude_scales(float("nan"))
    with pytest.raises(ValueError, match="light, moderate, severe"):
        DrydenTurbulence.at_altitude(ALTITUDE_M, "Moderate", AIRSPEED_M_S)


# --- the exact discretisation --------------------------------------------------------------


@pytest.mark.parametrize("component", [0, 1, 2])
@pytest.mark.parametrize("dt_over_t", [1e-4, 0.01, 0.5, 3.0, 50.0])
def test_discrete_model_has_the_continuous_autocorrelation(component, dt_over_t):
    """C Phi^k P C^T = R(k V dt) at every sample lag, for fine and very coarse dt (where an
    Euler step would be unstable), and P is the chain's stationary covariance."""
    length, airspeed, sigma = 80.0, 20.0, 1.7
    dt = dt_over_t * length / airspeed
    m = _discrete_model(1 if component == 0 else 2, sigma, length, airspeed, dt)
    assert np.allclose(m.phi @ m.p @ m.phi.T + m.qd, m.p, rtol=0, atol=1e-12 * np.abs(m.p).max())
    assert np.allclose(m.q_factor @ m.q_factor.T, m.qd, rtol=1e-10, atol=0)
    lags = np.array([0, 1, 2, 5, 20])
    model = [m.c @ np.linalg.matrix_power(m.phi, int(k)) @ m.p @ m.c for k in lags]
    theory = sigma**2 * _theory_rho(component, lags * dt * airspeed, length)
    assert np.allclose(model, theory, rtol=1e-9, atol=1e-13)


def test_first_sample_is_stationary():
    """The filters start from their stationary distribution: already the first sample has
    variance sigma^2 (from rest it would be 0). Over 1000 seeds the error's sd is 4.5 %."""
    first = np.array(
        [
            DrydenTurbulence((1.0, 0.0, 2.0), (300.0, 300.0, 100.0), 15.0, seed=s).series(1)[0]
            for s in range(1000)
        ]
    )
    assert np.mean(first[:, 0] ** 2) == pytest.approx(1.0, rel=0.2)
    assert np.mean(first[:, 2] ** 2) == pytest.approx(4.0, rel=0.2)


# --- statistics of a long realisation ------------------------------------------------------


def test_variance_within_10_percent(long_run):
    turb, y = long_run
    assert y.shape == (STAT_N, 3)
    assert np.mean(y**2, axis=0) == pytest.approx(np.square(turb.sigma_m_s), rel=0.10)
    assert np.abs(y.mean(axis=0)).max() < 0.05 * min(turb.sigma_m_s)


@pytest.mark.parametrize("component", [0, 1, 2])
def test_autocorrelation_at_one_length_scale(long_run, component):
    """rho(L): e^-1 for u, e^-1 / 2 for v and w, within 10 %."""
    turb, y = long_run
    length = turb.length_m[component]
    step_m = turb.airspeed_m_s * turb.dt_s
    lag = round(length / step_m)
    r = _autocov(y[:, component], lag)
    assert r[lag] / r[0] == pytest.approx(_theory_rho(component, lag * step_m, length), rel=0.10)


def test_integral_length_scale_of_u(long_run):
    """int_0^{3 L_u} rho_u(xi) dxi ~ L_u (1 - e^-3), compared with the theory's same sum."""
    turb, y = long_run
    length = turb.length_m[0]
    step_m = turb.airspeed_m_s * turb.dt_s
    max_lag = round(3 * length / step_m)
    r = _autocov(y[:, 0], max_lag)
    weights = np.ones(max_lag + 1)
    weights[[0, -1]] = 0.5  # trapezoid, the same rule for sample and theory
    measured = weights @ (r / r[0]) * step_m
    theory = weights @ _theory_rho(0, np.arange(max_lag + 1) * step_m, length) * step_m
    assert theory == pytest.approx(length * (1 - math.exp(-3)), rel=0.01)
    assert measured == pytest.approx(theory, rel=0.10)


# --- reproducibility -----------------------------------------------------------------------


def _turb(seed: int = 7, sigma=(1.0, 0.8, 0.6), **kw) -> DrydenTurbulence:
    return DrydenTurbulence(sigma, (200.0, 200.0, 60.0), 18.0, dt_s=0.02, seed=seed, **kw)


def test_same_seed_same_series_bit_for_bit():
    a, b = _turb(), _turb()
    assert a == b
    assert np.array_equal(a.series(3 * BLOCK + 17), b.series(3 * BLOCK + 17))
    assert not np.any(_turb(seed=8).series(100) == a.series(100))


def test_prefix_whatever_the_order_of_requests():
    n, m = 100, 10_000  # m crosses two block boundaries
    grown = _turb()
    short = grown.series(n)
    longer = grown.series(m)
    fresh = _turb().series(m)
    assert np.array_equal(longer, fresh)
    assert np.array_equal(short, fresh[:n])
    assert np.array_equal(_turb().series(BLOCK + 1), fresh[: BLOCK + 1])
    assert _turb().series(0).shape == (0, 3)
    longer[:] = 0.0  # the caller's copy: the cache is untouched
    assert np.array_equal(grown.series(m), fresh)


def test_zero_sigma_gives_zeros_and_leaves_the_others_alone():
    y = _turb().series(5000)
    z = _turb(sigma=(1.0, 0.0, 0.6)).series(5000)
    assert np.all(z[:, 1] == 0.0)
    assert np.array_equal(z[:, [0, 2]], y[:, [0, 2]])
    assert np.all(_turb(sigma=(0.0, 0.0, 0.0)).series(300) == 0.0)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"sigma_m_s": (1.0, -0.1, 1.0)}, "sigma_m_s"),
        ({"sigma_m_s": (1.0, 1.0, float("inf"))}, "sigma_m_s"),
        ({"sigma_m_s": (1.0, 1.0)}, "three"),
        ({"length_m": (100.0, 0.0, 50.0)}, "length_m"),
        ({"length_m": (100.0, float("nan"), 50.0)}, "length_m"),
        ({"airspeed_m_s": 0.0}, "airspeed_m_s"),
        ({"airspeed_m_s": -15.0}, "airspeed_m_s"),
        ({"dt_s": 0.0}, "dt_s"),
        ({"dt_s": float("nan")}, "dt_s"),
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
    ],
)
def test_bad_inputs_raise(kwargs, match):
    args = {
        "sigma_m_s": (1.0, 1.0, 1.0),
        "length_m": (100.0, 100.0, 50.0),
        "airspeed_m_s": 15.0,
        "dt_s": 0.01,
        "seed": 0,
    }
    with pytest.raises(ValueError, match=match):
        DrydenTurbulence(**(args | kwargs))


@pytest.mark.parametrize("n", [-1, 2.5, True])
def test_bad_sample_count_raises(n):
    with pytest.raises(ValueError, match="non-negative integer"):
        _turb().series(n)


def test_cache_is_not_part_of_the_value():
    a = _turb()
    a.series(10)
    assert dataclasses.asdict(a) == dataclasses.asdict(_turb())
    assert "_cache" not in repr(a) and hash(a) == hash(_turb())
    b = dataclasses.replace(a, seed=9)
    assert np.array_equal(b.series(50), _turb(seed=9).series(50))
