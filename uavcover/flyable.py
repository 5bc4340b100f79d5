"""Which vehicles the 6-DOF can fly, and the one-line answer for one it cannot.

A vehicle is flyable when its wing can carry the load factor limit below the stall angle at
the mission speed, and the 6-DOF trims it level and designs its autopilots there. For one
that is not, the speed (or mass) range that is flyable with the other parameters as given
is found by scanning and bisecting, and named in a ``ParameterError``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .params import ParameterError, Vehicle

SETUP_ERRORS = (ValueError, RuntimeError, ArithmeticError, LookupError)
"""What trim (ValueError) and the autopilot design (RuntimeError; KeyError when the linear
model has no short-period mode) raise when they fail."""


def stalls(airframe, speed_m_s: float, altitude_m: float, n_max: float) -> bool:
    """True if a level turn at load factor ``n_max`` needs more lift than the wing gives at
    its stall angle: n_max W > q S (CL0 + CL_alpha alpha_stall)."""
    from .sixdof.atmosphere import isa_density

    q_s = 0.5 * isa_density(altitude_m) * speed_m_s**2 * airframe.wing_area_m2
    cl_stall = airframe.CL0 + airframe.CL_alpha * airframe.alpha_stall_rad
    return n_max * airframe.weight_N > q_s * cl_stall


def sixdof_flies(
    airframe, speed_m_s: float, altitude_m: float, tau_s: float, n_max: float = Vehicle.n_max
) -> bool:
    """True if ``airframe`` turns at ``n_max`` below the stall at ``speed_m_s`` and the 6-DOF
    trims it level there and designs its autopilots."""
    from .sixdof import design_autopilot
    from .sixdof.trim import trim_level

    if stalls(airframe, speed_m_s, altitude_m, n_max):
        return False
    try:
        design_autopilot(airframe, trim_level(airframe, speed_m_s, altitude_m), tau_s)
    except SETUP_ERRORS:
        return False
    return True


def flyable_interval(ok, value: float, lo: float, hi: float, points: int = 25, halvings: int = 6):
    """The interval of x in [lo, hi] where ``ok(x)`` holds, nearest ``value``; None if none.

    A geometric grid of ``points`` finds where ``ok`` holds; each end of the run of good
    points nearest ``value`` is then bisected ``halvings`` times against its bad neighbour.
    The ends returned are good points (an end on the grid's edge is that edge).
    """
    grid = np.geomspace(lo, hi, points)
    good = [bool(ok(x)) for x in grid]
    if not any(good):
        return None
    runs, i = [], 0
    while i < points:
        if good[i]:
            j = i
            while j + 1 < points and good[j + 1]:
                j += 1
            runs.append((i, j))
            i = j + 1
        else:
            i += 1

    def gap(run):
        a, b = grid[run[0]], grid[run[1]]
        return 0.0 if a <= value <= b else min(abs(np.log(value / a)), abs(np.log(value / b)))

    i, j = min(runs, key=gap)

    def edge(good_x, bad_x):
        for _ in range(halvings):
            mid = math.sqrt(good_x * bad_x)
            good_x, bad_x = (mid, bad_x) if ok(mid) else (good_x, mid)
        return good_x

    low = grid[i] if i == 0 else edge(grid[i], grid[i - 1])
    high = grid[j] if j == points - 1 else edge(grid[j], grid[j + 1])
    return float(low), float(high)


def _inward(low: float, high: float, digits: int) -> tuple[float, float]:
    """Round an interval inward to ``digits`` decimals (every printed value is flyable)."""
    k = 10.0**digits
    return math.ceil(low * k - 1e-9) / k, math.floor(high * k + 1e-9) / k


def envelope_error(vehicle, airframe, altitude_m: float, tau_s: float, cause) -> ParameterError:
    """The one-line error for a vehicle the 6-DOF cannot trim or design autopilots for.

    Names the key the user changed (speed first, then mass, then the rest of the airframe)
    and the range of speed (or mass) that works with the other parameters as given, found
    by scanning and bisecting (``flyable_interval``).
    """
    from .sixdof import NavionAirframe

    v, m = vehicle.speed_m_s, vehicle.mass_kg
    where = f"at {altitude_m:g} m"
    n_max = vehicle.n_max
    speeds = flyable_interval(
        lambda x: sixdof_flies(airframe, x, altitude_m, tau_s, n_max), v, 2.0, 150.0
    )
    speed_text = None
    if speeds is not None:
        a, b = _inward(*speeds, 1)
        speed_text = f"{a:.1f}-{b:.1f} m/s {where}"
    default = Vehicle()
    changed = [
        k
        for k in ("speed_m_s", "mass_kg", "wing_area_m2", "span_m", "cd0", "oswald_e")
        if getattr(vehicle, k) != getattr(default, k)
    ]
    others = [k for k in changed if k != "speed_m_s"]
    speed_to_blame = "speed_m_s" in changed or "mass_kg" not in changed
    if speeds is not None and not speeds[0] <= v <= speeds[1] and speed_to_blame:
        head, also = f"vehicle.speed_m_s={v:g}", ""
        if "speed_m_s" not in changed and others:
            head = f"vehicle.{others[0]}={getattr(vehicle, others[0]):g}"
            also = f" (vehicle.speed_m_s={v:g} is outside it)"
        return ParameterError(
            f"{head}: the 6-DOF flies this airframe (level trim, autopilot design, a turn at "
            f"n_max = {n_max:g} below the stall) at {speed_text}{also}"
        )

    def mass_ok(x: float) -> bool:
        shape = dataclasses.replace(vehicle, mass_kg=float(x))
        return sixdof_flies(NavionAirframe.from_vehicle(shape), v, altitude_m, tau_s, n_max)

    navion_loading = NavionAirframe().mass_kg / NavionAirframe().wing_area_m2
    m_ref = navion_loading * vehicle.wing_area_m2  # the Navion's wing loading on this wing
    masses = flyable_interval(mass_ok, m, m_ref / 100.0, m_ref * 100.0)
    if masses is not None and not masses[0] <= m <= masses[1]:
        a, b = masses
        digits = max(0, 2 - math.floor(math.log10(a)))
        a, b = _inward(a, b, digits)
        hint = f"; at {m:g} kg it does for {speed_text}" if speed_text else ""
        return ParameterError(
            f"vehicle.mass_kg={m:g}: at {v:g} m/s and {altitude_m:g} m the 6-DOF flies this "
            f"airframe (level trim, autopilot design, a turn at n_max = {n_max:g} below the "
            f"stall) at {a:g}-{b:g} kg{hint}"
        )
    reason = str(cause).strip().splitlines()[0] if str(cause).strip() else type(cause).__name__
    keys = ", ".join(f"vehicle.{k}={getattr(vehicle, k):g}" for k in changed) or "vehicle"
    found = f" (it flies at {speed_text})" if speed_text else ""
    return ParameterError(f"{keys}: the 6-DOF cannot fly this vehicle: {reason}{found}")


def build_aircraft(vehicle: Vehicle, altitude_m: float, tau_s: float, dt_int_s: float):
    """The 6-DOF aircraft for ``vehicle`` (the 1/10 Navion resized to it), or the
    ``ParameterError`` of :func:`envelope_error` if it cannot be flown."""
    from .sixdof import NavionAirframe
    from .sixdof.sim import SixDofAircraft

    airframe = NavionAirframe.from_vehicle(vehicle)
    cause: BaseException = ValueError(
        f"a level turn at n_max = {vehicle.n_max:g} stalls the wing "
        f"(alpha > {math.degrees(airframe.alpha_stall_rad):g} deg)"
    )
    if not stalls(airframe, vehicle.speed_m_s, altitude_m, vehicle.n_max):
        try:
            return SixDofAircraft(
                speed_m_s=vehicle.speed_m_s,
                altitude_m=altitude_m,
                tau_s=tau_s,
                dt_int_s=dt_int_s,
                airframe=airframe,
                n_max=vehicle.n_max,
            )
        except SETUP_ERRORS as ex:
            cause = ex
    raise envelope_error(vehicle, airframe, altitude_m, tau_s, cause) from None
