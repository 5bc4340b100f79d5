"""Dryden continuous turbulence at low altitude (MIL-F-8785C 3.7.2, MIL-HDBK-1797 app. A).

The model: three independent, zero-mean, stationary Gaussian gust velocities, frozen in
space and swept past the aircraft at its airspeed V (Taylor's hypothesis, xi = V tau):

- longitudinal u, autocorrelation R_u(xi) = sigma_u^2 exp(-xi / L_u), the first-order
  form filter H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + L_u s / V);
- lateral v and vertical w, R(xi) = sigma^2 (1 - xi / (2 L)) exp(-xi / L), the form
  filter H(s) = sigma sqrt(L / (pi V)) (1 + sqrt(3) L s / V) / (1 + L s / V)^2.

Scales and intensities are the low-altitude ones (MIL-F-8785C 3.7.2.3, MIL-HDBK-1797
figs. for h < 1000 ft), with h the altitude above ground in ft, clipped to [10, 1000] ft:
L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20 and
sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4, W20 the wind speed at 20 ft
(15, 30, 45 kt for light, moderate, severe turbulence). Above 1000 ft the standard
interpolates to the medium/high-altitude model; here the scales are held at their
1000 ft values instead.

The frame: the low-altitude turbulence axes of MIL-F-8785C, aligned with the mean wind:
u along the mean wind, v across it to the right, w down.

The realisation: each filter is a continuous linear state space dx = A x dt + B dW,
y = C x, driven by unit white noise. It is discretised exactly at the sample interval:
Phi = expm(A dt) and Qd = int_0^dt expm(A s) B B^T expm(A^T s) ds (Van Loan's method),
so the sampled sequence has the continuous model's variance and autocorrelation at the
sample instants for any dt, with no Euler error. C is scaled so that the stationary
variance of y is exactly sigma^2, and each filter starts from a draw of its stationary
distribution (no transient). Samples are made in fixed blocks of ``BLOCK`` samples, the
noise of block k of component c drawn from ``np.random.default_rng([seed, c, k])`` and
the filter state carried from block to block, so a sample depends on the seed and its
index only, not on how many samples were asked for or in what order.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass

import numpy as np
from scipy.linalg import cholesky, eigh, expm, solve_discrete_lyapunov
from scipy.signal import lfilter

KNOT_M_S = 0.514444
"""One knot [m/s]."""

FT_M = 0.3048
"""One foot [m]."""

W20_M_S: dict[str, float] = {
    "light": 15.0 * KNOT_M_S,
    "moderate": 30.0 * KNOT_M_S,
    "severe": 45.0 * KNOT_M_S,
}
"""Wind speed at 20 ft [m/s] per intensity (MIL-F-8785C 3.7.2.3, MIL-HDBK-1797)."""

INTENSITIES = ("light", "moderate", "severe")
"""The turbulence intensities of ``W20_M_S``, mildest first."""

LOW_ALTITUDE_RANGE_FT = (10.0, 1000.0)
"""Altitudes [ft] the low-altitude scales are defined over; others are clipped to it."""

BLOCK = 4096
"""Samples per generated block: the unit of seeding and of the cache."""

COMPONENTS = ("u", "v", "w")


def _clipped_altitude_ft(altitude_m: float) -> float:
    """Altitude [ft] clipped to ``LOW_ALTITUDE_RANGE_FT`` from an altitude [m]."""
    h = float(altitude_m)
    if not math.isfinite(h):
        raise ValueError(f"altitude_m must be finite, got {altitude_m!r}")
    lo, hi = LOW_ALTITUDE_RANGE_FT
    return min(max(h / FT_M, lo), hi)


def low_altitude_scales(altitude_m: float) -> tuple[float, float, float]:
    """Low-altitude turbulence length scales (MIL-F-8785C 3.7.2.3).

    Parameters
    ----------
    altitude_m : float
        Altitude above ground [m]; clipped to [10, 1000] ft, the low-altitude range.

    Returns
    -------
    tuple of float
        (L_u, L_v, L_w) [m]: L_w = h and L_u = L_v = h / (0.177 + 0.000823 h)^1.2, h in ft.

    Raises
    ------
    ValueError
        If the altitude is not finite.
    """
    h = _clipped_altitude_ft(altitude_m)
    l_w = h
    l_uv = h / (0.177 + 0.000823 * h) ** 1.2
    return (l_uv * FT_M, l_uv * FT_M, l_w * FT_M)


def low_altitude_sigmas(altitude_m: float, intensity: str) -> tuple[float, float, float]:
    """Low-altitude turbulence RMS intensities (MIL-F-8785C 3.7.2.3).

    Parameters
    ----------
    altitude_m : float
        Altitude above ground [m]; clipped to [10, 1000] ft, the low-altitude range.
    intensity : str
        One of ``INTENSITIES``: "light", "moderate" or "severe".

    Returns
    -------
    tuple of float
        (sigma_u, sigma_v, sigma_w) [m/s]: sigma_w = 0.1 W20 and
        sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4, h in ft.

    Raises
    ------
    ValueError
        If the intensity is not one of ``INTENSITIES`` or the altitude is not finite.
    """
    if intensity not in W20_M_S:
        raise ValueError(
            f"unknown turbulence intensity {intensity!r}; allowed: {', '.join(INTENSITIES)}"
        )
    h = _clipped_altitude_ft(altitude_m)
    sigma_w = 0.1 * W20_M_S[intensity]
    sigma_uv = sigma_w / (0.177 + 0.000823 * h) ** 0.4
    return (sigma_uv, sigma_uv, sigma_w)


def _continuous_model(order: int, time_scale_s: float) -> tuple[np.ndarray, ...]:
    """Unnormalised state space (A, B, C) of a Dryden form filter with T = L / V [s].

    order 1 (u): 1 / (1 + T s), the state x' = (-x + noise) / T, y = x.
    order 2 (v, w): (1 + sqrt(3) T s) / (1 + T s)^2 as two first-order lags in cascade,
    x2 = noise / (1 + T s) and x1 = x2 / (1 + T s), so y = (1 + sqrt(3) T s) x1
    = (1 - sqrt(3)) x1 + sqrt(3) x2. A is upper triangular, so is expm(A dt).
    """
    t = time_scale_s
    if order == 1:
        return np.array([[-1.0 / t]]), np.array([[1.0 / t]]), np.array([1.0])
    a = np.array([[-1.0 / t, 1.0 / t], [0.0, -1.0 / t]])
    b = np.array([[0.0], [1.0 / t]])
    c = np.array([1.0 - math.sqrt(3.0), math.sqrt(3.0)])
    return a, b, c


def _psd_factor(q: np.ndarray) -> np.ndarray:
    """A lower factor F with F F^T = q for a symmetric positive semidefinite q."""
    try:
        return cholesky(q, lower=True)
    except np.linalg.LinAlgError:  # numerically singular (dt << L / V): a clipped eigen-root
        w, v = eigh(q)
        return v * np.sqrt(np.clip(w, 0.0, None))


@dataclass(frozen=True)
class _DiscreteModel:
    """Exact sampled form of one normalised form filter.

    x_{k+1} = phi x_k + q_factor z_k with z_k ~ N(0, I); y_k = c x_k. ``p`` is the
    stationary covariance of x (phi p phi^T + qd = p), ``c`` is scaled so c p c^T = sigma^2.
    """

    phi: np.ndarray
    qd: np.ndarray
    q_factor: np.ndarray
    p: np.ndarray
    p_factor: np.ndarray
    c: np.ndarray


def _discrete_model(order: int, sigma: float, length_m: float, airspeed_m_s: float, dt_s: float):
    """The exact discretisation (Van Loan) of a Dryden form filter, normalised to sigma."""
    a, b, c = _continuous_model(order, length_m / airspeed_m_s)
    n = a.shape[0]
    # Van Loan over h = dt / 2^s with |A| h <= 1 (its blocks hold exp(+-A h), which cancel
    # badly for |A| dt >> 1), then doubled s times, Qd(2h) = Phi(h) Qd(h) Phi(h)^T + Qd(h),
    # which only adds positive semidefinite terms
    steps = max(0, math.ceil(math.log2(max(np.abs(a).sum(axis=0).max() * dt_s, 1.0))))
    h = dt_s / 2.0**steps
    # expm([[-A, B B^T], [0, A^T]] h) = [[., Phi(h)^-1 Qd(h)], [0, Phi(h)^T]]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -a
    m[:n, n:] = b @ b.T
    m[n:, n:] = a.T
    e = expm(m * h)
    phi_h = e[n:, n:].T
    qd = phi_h @ e[:n, n:]
    for _ in range(steps):
        qd = phi_h @ qd @ phi_h.T + qd
        phi_h = phi_h @ phi_h
    qd = 0.5 * (qd + qd.T)
    phi = np.triu(expm(a * dt_s))  # expm of an upper-triangular A is upper triangular
    p = solve_discrete_lyapunov(phi, qd)
    p = 0.5 * (p + p.T)
    c = c * (sigma / math.sqrt(float(c @ p @ c)))
    return _DiscreteModel(phi, qd, _psd_factor(qd), p, _psd_factor(p), c)


def _check_positive(name: str, value: float, allow_zero: bool = False) -> float:
    x = float(value)
    ok = math.isfinite(x) and (x >= 0.0 if allow_zero else x > 0.0)
    if not ok:
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} must be finite and {bound}, got {value!r}")
    return x


def _triple(name: str, values, allow_zero: bool) -> tuple[float, float, float]:
    try:
        items = tuple(values)
    except TypeError:
        raise ValueError(f"{name} must be three numbers (u, v, w), got {values!r}") from None
    if len(items) != 3:
        raise ValueError(f"{name} must be three numbers (u, v, w), got {values!r}")
    return tuple(
        _check_positive(f"{name}[{k}] ({COMPONENTS[k]})", x, allow_zero)
        for k, x in enumerate(items)
    )


@dataclass(frozen=True)
class DrydenTurbulence:
    """A seeded, reproducible Dryden turbulence realisation sampled in time.

    Parameters
    ----------
    sigma_m_s : tuple of float
        RMS gust velocities (sigma_u, sigma_v, sigma_w) [m/s], each >= 0; a component
        with sigma 0 is identically zero.
    length_m : tuple of float
        Length scales (L_u, L_v, L_w) [m], each > 0.
    airspeed_m_s : float
        Airspeed V [m/s] > 0 that converts distance to time (frozen field, xi = V t).
    dt_s : float, optional
        Sample interval [s] > 0. Default 0.01.
    seed : int, optional
        Non-negative seed of the realisation. Default 0.

    Notes
    -----
    Samples are generated in blocks of ``BLOCK`` and cached on the instance, so repeated
    and growing requests cost only the new blocks. The cache is not shared between
    instances and is not thread safe; equal instances give equal samples.
    """

    sigma_m_s: tuple[float, float, float]
    length_m: tuple[float, float, float]
    airspeed_m_s: float
    dt_s: float = 0.01
    seed: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "sigma_m_s", _triple("sigma_m_s", self.sigma_m_s, True))
        object.__setattr__(self, "length_m", _triple("length_m", self.length_m, False))
        object.__setattr__(self, "airspeed_m_s", _check_positive("airspeed_m_s", self.airspeed_m_s))
        object.__setattr__(self, "dt_s", _check_positive("dt_s", self.dt_s))
        if isinstance(self.seed, bool):
            raise ValueError(f"seed must be a non-negative integer, got {self.seed!r}")
        try:
            seed = operator.index(self.seed)
        except TypeError:
            raise ValueError(f"seed must be a non-negative integer, got {self.seed!r}") from None
        if seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {self.seed!r}")
        object.__setattr__(self, "seed", int(seed))
        # a plain attribute, not a field: out of eq, hash, repr, asdict and cache keys
        object.__setattr__(self, "_cache", {})

    @classmethod
    def at_altitude(
        cls,
        altitude_m: float,
        intensity: str,
        airspeed_m_s: float,
        dt_s: float = 0.01,
        seed: int = 0,
    ) -> DrydenTurbulence:
        """The low-altitude model's turbulence at an altitude and intensity.

        Parameters
        ----------
        altitude_m : float
            Altitude above ground [m], clipped to [10, 1000] ft for the scales.
        intensity : str
            "light", "moderate" or "severe".
        airspeed_m_s : float
            Airspeed [m/s] > 0.
        dt_s : float, optional
            Sample interval [s] > 0. Default 0.01.
        seed : int, optional
            Non-negative seed. Default 0.

        Returns
        -------
        DrydenTurbulence
            With ``low_altitude_sigmas`` and ``low_altitude_scales`` at that altitude.
        """
        return cls(
            sigma_m_s=low_altitude_sigmas(altitude_m, intensity),
            length_m=low_altitude_scales(altitude_m),
            airspeed_m_s=airspeed_m_s,
            dt_s=dt_s,
            seed=seed,
        )

    def _model(self, component: int) -> _DiscreteModel:
        key = ("model", component)
        if key not in self._cache:
            order = 1 if component == 0 else 2
            self._cache[key] = _discrete_model(
                order,
                self.sigma_m_s[component],
                self.length_m[component],
                self.airspeed_m_s,
                self.dt_s,
            )
        return self._cache[key]

    def _blocks(self, component: int, count: int) -> list[np.ndarray]:
        """The first ``count`` output blocks of a component, generating the missing ones."""
        blocks, state = self._cache.setdefault(("blocks", component), ([], [None]))
        if len(blocks) >= count:
            return blocks
        model = self._model(component)
        phi = model.phi
        n = phi.shape[0]
        for k in range(len(blocks), count):
            rng = np.random.default_rng([self.seed, component, k])
            x0 = state[0]
            if x0 is None:  # the first block starts from the stationary distribution
                x0 = model.p_factor @ rng.standard_normal(n)
            noise = model.q_factor @ rng.standard_normal((n, BLOCK))
            # x_{j+1} = phi x_j + noise_j, back-substituted over the triangular phi:
            # each state is a first-order recursion driven by its noise and the states below
            x = np.empty((n, BLOCK + 1))
            for i in range(n - 1, -1, -1):
                drive = noise[i] + phi[i, i + 1 :] @ x[i + 1 :, :-1]
                x[i] = lfilter([1.0], [1.0, -phi[i, i]], np.concatenate(([x0[i]], drive)))
            state[0] = x[:, BLOCK].copy()
            blocks.append(model.c @ x[:, :BLOCK])
        return blocks

    def series(self, n: int) -> np.ndarray:
        """The first n samples of the realisation.

        Parameters
        ----------
        n : int
            Number of samples >= 0, at t = 0, dt, ..., (n - 1) dt [s].

        Returns
        -------
        numpy.ndarray
            (n, 3) gust velocities (u, v, w) [m/s]: u along the mean wind, v across it to
            the right, w down. The same parameters and seed always give the same samples,
            and ``series(n)`` equals ``series(m)[:n]`` bit for bit for m > n.

        Raises
        ------
        ValueError
            If n is not a non-negative integer.
        """
        if isinstance(n, bool):
            raise ValueError(f"n must be a non-negative integer, got {n!r}")
        try:
            n = operator.index(n)
        except TypeError:
            raise ValueError(f"n must be a non-negative integer, got {n!r}") from None
        if n < 0:
            raise ValueError(f"n must be a non-negative integer, got {n!r}")
        out = np.zeros((n, 3))
        count = -(-n // BLOCK)
        for component in range(3):
            if self.sigma_m_s[component] == 0.0 or n == 0:
                continue
            blocks = self._blocks(component, count)
            out[:, component] = np.concatenate(blocks[:count])[:n]
        return out
