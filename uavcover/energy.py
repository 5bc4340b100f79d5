"""Power and energy: eqs. (6c)-(6d) and (13)-(15), and the airframe's own drag.

The ledger holds the paper's usable energy E_total = charge x voltage x motor efficiency,
the energy the motor delivers; every power here is drawn from it, so a bigger battery (or a
better motor) flies longer in proportion. Three laws give the draw P(n) at load factor n:

- ``simplified`` and ``polar``: both lines of eq. (14) have the form P_p (1 + k n^2),
  parasitic power times one plus the induced-to-parasitic ratio k at n = 1 scaled by n^2.
  The paper's second line takes k = 3 (the minimum-power condition); the general polar
  (first line) gives k = W^2 / ((q S)^2 pi AR e C_D0) for the airframe. Both keep the
  paper's level-flight power, a property of the vehicle (``Vehicle.level_power_w``,
  188.383 W), and scale it: P(n) = P_level (1 + k n^2) / (1 + k).
- ``airframe``: the drag of the airframe the 6-DOF flies, P(n) = v D(v, n) / eta_prop with
  D = q S C_D(C_L), C_L = n W / (q S) and the parabolic polar of
  ``NavionAirframe.drag_coefficient``. From the battery's stored energy that is
  v D / (eta_prop eta_motor) (``PowerModel.battery_power_w``). On the 6-DOF the ledger takes
  the simulated thrust power T v / eta_prop sample by sample (``PowerModel.flight_power_w``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # annotations only: params builds its power model from here
    from .params import Battery, Vehicle

SIMPLIFIED_INDUCED_RATIO = 3.0
"""k of eq. (14), second line: induced = 3 x parasitic drag at n = 1."""


def polar_induced_ratio(vehicle: Vehicle) -> float:
    """k of the general drag polar, eq. (14) first line: D_induced / D_parasitic at n = 1."""
    q_s = 0.5 * vehicle.air_density_kg_m3 * vehicle.speed_m_s**2 * vehicle.wing_area_m2
    induced = vehicle.weight_n**2 / (q_s * math.pi * vehicle.aspect_ratio * vehicle.oswald_e)
    return induced / (q_s * vehicle.cd0)


def aero_power_w(vehicle: Vehicle, n: float | np.ndarray, law: str = "simplified"):
    """Aerodynamic power v D at load factor n, eq. (14) as printed (no efficiencies) [W]."""
    q = 0.5 * vehicle.air_density_kg_m3 * vehicle.speed_m_s**2
    parasitic = vehicle.speed_m_s * q * vehicle.wing_area_m2 * vehicle.cd0
    k = SIMPLIFIED_INDUCED_RATIO if law == "simplified" else polar_induced_ratio(vehicle)
    return parasitic * (1.0 + k * np.asarray(n) ** 2)


@dataclass(frozen=True)
class AirframeDrag:
    """The airframe's drag polar at the planned airspeed: what ``power.law=airframe`` needs.

    Attributes
    ----------
    speed_m_s : airspeed v [m/s].
    q_s_n : dynamic pressure times wing area, 1/2 rho v^2 S [N].
    weight_n : weight m g [N].
    cd_min, cl_min_drag, k : C_Dmin, C_L,minD and K of ``NavionAirframe``'s polar [-].
    propeller_efficiency : thrust power over shaft power [-].
    """

    speed_m_s: float
    q_s_n: float
    weight_n: float
    cd_min: float
    cl_min_drag: float
    k: float
    propeller_efficiency: float

    @classmethod
    def of(cls, vehicle: Vehicle) -> AirframeDrag:
        """The polar of the 6-DOF airframe built from ``vehicle`` (same numbers, same code)."""
        from .sixdof.airframe import NavionAirframe  # only this law needs the 6-DOF package

        af = NavionAirframe.from_vehicle(vehicle)
        q_s = 0.5 * vehicle.air_density_kg_m3 * vehicle.speed_m_s**2 * vehicle.wing_area_m2
        return cls(
            vehicle.speed_m_s,
            q_s,
            vehicle.weight_n,
            af.cd_min,
            af.cl_min_drag,
            af.induced_drag_factor,
            vehicle.propeller_efficiency,
        )

    def drag_n(self, n: float | np.ndarray) -> np.ndarray:
        """D = q S C_D(n W / (q S)) [N]."""
        cl = np.asarray(n, dtype=float) * self.weight_n / self.q_s_n
        return self.q_s_n * (self.cd_min + self.k * (cl - self.cl_min_drag) ** 2)

    def shaft_power_w(self, n: float | np.ndarray) -> np.ndarray:
        """v D / eta_prop: the power the motor delivers to hold v at load factor n [W]."""
        return self.speed_m_s * self.drag_n(n) / self.propeller_efficiency


@dataclass(frozen=True)
class PowerModel:
    """Power drawn from the usable energy E_total at a load factor.

    Attributes
    ----------
    level_power_w : power in straight-and-level flight [W]: the vehicle's
        ``level_power_w`` (simplified, polar) or the airframe's (airframe).
    induced_ratio : k, induced over parasitic power at n = 1 [-] (simplified, polar).
    constant : if True the draw is ``level_power_w`` whatever the maneuver (Fig. 13's case).
    drag : the airframe's polar for ``power.law=airframe``, else None.
    motor_efficiency : Table 1's, to convert to the battery's electric power [-].
    """

    level_power_w: float
    motor_efficiency: float
    induced_ratio: float = SIMPLIFIED_INDUCED_RATIO
    constant: bool = False
    drag: AirframeDrag | None = None

    @classmethod
    def build(cls, vehicle: Vehicle, battery: Battery, mode: str, law: str) -> PowerModel:
        """The model for ``power=mode`` and ``power.law=law``."""
        constant = mode == "constant"
        if law == "airframe":
            drag = AirframeDrag.of(vehicle)
            level = float(drag.shaft_power_w(1.0))
            return cls(level, battery.motor_efficiency, 0.0, constant, drag)
        k = SIMPLIFIED_INDUCED_RATIO if law == "simplified" else polar_induced_ratio(vehicle)
        return cls(vehicle.level_power_w, battery.motor_efficiency, k, constant, None)

    def power_w(self, n: float | np.ndarray) -> float | np.ndarray:
        """Power drawn at load factor n [W]; n = 1 is eq. (13). The planner predicts with it."""
        if self.constant:
            return np.full_like(np.asarray(n, dtype=float), self.level_power_w)
        if self.drag is not None:
            return self.drag.shaft_power_w(n)
        k = self.induced_ratio
        return self.level_power_w * (1.0 + k * np.asarray(n) ** 2) / (1.0 + k)

    def battery_power_w(self, n: float | np.ndarray) -> float | np.ndarray:
        """Electric power out of the battery, ``power_w`` / motor efficiency [W]."""
        return np.asarray(self.power_w(n)) / self.motor_efficiency

    def flight_power_w(self, flight: dict[str, np.ndarray]) -> np.ndarray:
        """Power drawn at each sample of a flown step (an executor's ``fly`` output) [W].

        ``power.law=airframe`` on an executor that reports thrust (the 6-DOF): the simulated
        thrust power T v / eta_prop. Otherwise the law at each sample's load factor (on the
        kinematic model that is eq. (15)'s n at the planned airspeed); ``power=constant``:
        the level power throughout.
        """
        n = np.asarray(flight["load_factor"], dtype=float)
        if self.constant:
            return np.full_like(n, self.level_power_w)
        if self.drag is not None and "thrust_n" in flight and "airspeed_m_s" in flight:
            thrust = np.asarray(flight["thrust_n"], dtype=float)
            speed = np.asarray(flight["airspeed_m_s"], dtype=float)
            return thrust * speed / self.drag.propeller_efficiency
        return np.asarray(self.power_w(n), dtype=float)

    def level_endurance_s(self, battery: Battery) -> float:
        """How long straight-and-level flight lasts on ``battery`` [s]."""
        return battery.usable_energy_j / float(self.power_w(1.0))


def drain(energy_j: float, power_w: np.ndarray, dt_s: float) -> tuple[np.ndarray, int]:
    """Energy ledger of eq. (6c): energy left after each sample, and how many samples fit.

    Returns the energy left after each of the samples that the battery can pay for
    (never negative) and their count; a count below ``len(power_w)`` means the battery
    ran out during the next sample.
    """
    left = energy_j - np.cumsum(np.asarray(power_w, dtype=float) * dt_s)
    fits = int(np.searchsorted(-left, 0.0, side="right"))  # left is decreasing
    return left[:fits], fits
