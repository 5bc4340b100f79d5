"""Tracking error of the flown path against the 3-DOF plan: the paper's Fig. 11 measure.

The paper (Sec. 5.2): "percent tracking error (distance between desired position versus
actual position as a percent of total distance traveled) for the entire mission". Three
readings of it are computed here (docs/reproduction.md says which is the paper's and why):

(A) ``tracking_error_pct``, the chosen one: the distance between the planned position
    (``x_plan_m``, ``y_plan_m``: the 3-DOF prediction made at the start of each step from
    the fed-back flown state) and the flown one, as % of the distance travelled up to that
    sample (floored at ``MIN_DISTANCE_M``); its maximum over the mission.
(B) ``tracking_error_final_distance_pct``: the same distance as % of the mission's whole
    distance flown. B <= A at every sample, so max B <= max A.
(C) ``tracking_error_open_loop_pct``: the distance from the open-loop 3-DOF path (the
    commanded turn rates integrated by eqs. (5h)-(5i) from the entry, never re-anchored)
    as % of the whole distance flown; its maximum.

Arrays follow the ``trajectory.csv`` layout: one element per sample, row 0 the entry (where
the plan is the entry itself and no rate has been commanded yet). Pure numpy: no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MIN_DISTANCE_M = 100.0
"""Floor of reading A's divisor [m]: over the first 100 m (7 s at 14.24 m/s) the error is
divided by 100 m rather than by a vanishing distance (0 / 0 at the entry, where the error is
0 by construction). The first roll-in from the trimmed entry puts a few centimetres of
cross-track error into the first second, whatever the autopilot; divided by the metres
flown by then it would read as whole percents. Any mission longer than 100 m keeps A >= B
at every sample."""

KEY = "tracking_error_pct"
"""summary.json key of the chosen reading (A)."""
KEY_FINAL_DISTANCE = "tracking_error_final_distance_pct"
"""summary.json key of reading B."""
KEY_OPEN_LOOP = "tracking_error_open_loop_pct"
"""summary.json key of reading C."""
KEYS = (KEY, KEY_FINAL_DISTANCE, KEY_OPEN_LOOP)


@dataclass(frozen=True)
class TrackingError:
    """Per sample: planned-vs-flown distance, distance travelled so far, reading A."""

    error_m: np.ndarray
    distance_m: np.ndarray
    pct: np.ndarray  # reading A: 100 error / max(distance, MIN_DISTANCE_M)

    @property
    def max_pct(self) -> float:
        """Reading A: the largest ``pct`` over the mission (NaN for no samples)."""
        return _nanmax(self.pct)


def _nanmax(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(finite.max()) if finite.size else float("nan")


def distance_so_far(x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
    """Length of the flown polyline from row 0 to each sample [m]; 0 at row 0, non-decreasing."""
    x, y = np.asarray(x_m, float), np.asarray(y_m, float)
    if x.size == 0:
        return np.zeros(0)
    return np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))))


def tracking_error(
    x_m: np.ndarray,
    y_m: np.ndarray,
    x_plan_m: np.ndarray,
    y_plan_m: np.ndarray,
    min_distance_m: float = MIN_DISTANCE_M,
) -> TrackingError:
    """Per-sample error [m], distance so far [m] and reading A [%].

    A divides by the distance so far, floored at ``min_distance_m`` (> 0) so the entry's
    0 / 0 and the first metres' near-0 / near-0 stay finite (see ``MIN_DISTANCE_M``).
    """
    if not min_distance_m > 0:
        raise ValueError(f"min_distance_m must be > 0, got {min_distance_m}")
    x, y = np.asarray(x_m, float), np.asarray(y_m, float)
    error = np.hypot(np.asarray(x_plan_m, float) - x, np.asarray(y_plan_m, float) - y)
    distance = distance_so_far(x, y)
    pct = 100.0 * error / np.maximum(distance, min_distance_m)
    return TrackingError(error, distance, pct)


def open_loop_plan(
    omega_rad_s: np.ndarray,
    x0_m: float,
    y0_m: float,
    psi0_rad: float,
    speed_m_s: float,
    dt_s: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The commanded rates flown open loop by eqs. (5h)-(5i) from the entry pose.

    ``omega_rad_s[n]`` is the rate commanded over the step into sample n (``omega_rad_s[0]``
    is ignored): psi_n = psi_(n-1) + w_n dt, x_n = x_(n-1) + v dt cos(psi_n), likewise y.
    Returns x, y of the same length as ``omega_rad_s``, row 0 the entry.
    """
    w = np.asarray(omega_rad_s, float)
    if w.size == 0:
        return np.zeros(0), np.zeros(0)
    psi = psi0_rad + np.cumsum(w[1:] * dt_s)
    step = speed_m_s * dt_s
    x = np.concatenate(([x0_m], x0_m + np.cumsum(step * np.cos(psi))))
    y = np.concatenate(([y0_m], y0_m + np.cumsum(step * np.sin(psi))))
    return x, y


def summary(
    x_m: np.ndarray,
    y_m: np.ndarray,
    x_plan_m: np.ndarray,
    y_plan_m: np.ndarray,
    omega_rad_s: np.ndarray,
    psi0_rad: float,
    speed_m_s: float,
    dt_s: float,
    min_distance_m: float = MIN_DISTANCE_M,
) -> dict[str, float]:
    """Readings A, B and C (maxima over the mission, %) under their summary.json keys.

    The entry pose of C is row 0 of ``x_m``, ``y_m`` with heading ``psi0_rad``. A mission
    that never travels (distance flown 0) gives NaN for all three.
    """
    per_sample = tracking_error(x_m, y_m, x_plan_m, y_plan_m, min_distance_m)
    flown = float(per_sample.distance_m[-1]) if per_sample.distance_m.size else 0.0
    if flown <= 0.0:
        return dict.fromkeys(KEYS, float("nan"))
    x, y = np.asarray(x_m, float), np.asarray(y_m, float)
    ox, oy = open_loop_plan(omega_rad_s, float(x[0]), float(y[0]), psi0_rad, speed_m_s, dt_s)
    open_loop_m = np.hypot(ox - x, oy - y)
    return {
        KEY: per_sample.max_pct,
        KEY_FINAL_DISTANCE: 100.0 * _nanmax(per_sample.error_m) / flown,
        KEY_OPEN_LOOP: 100.0 * _nanmax(open_loop_m) / flown,
    }
