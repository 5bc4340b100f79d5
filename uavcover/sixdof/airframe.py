"""Airframe of the paper's UAV: a geometric 1/10-scale Navion (paper Section 4).

The paper's DATCOM coefficients are not published; the textbook Navion stability and control
derivatives (Nelson, *Flight Stability and Automatic Control*, 2nd ed., appendix B; reference
condition sea level, u0 = 176 ft/s, CL = 0.41) stand in for them.  Non-dimensional derivatives
are scale-free; the geometry is scaled (lengths x k, areas x k^2, mass x k^3, inertias x k^5).

Axes: the body x-axis is Nelson's reference stability axis, so alpha is measured from it, Cm0 = 0
and CL0 = 0.41 is the lift at alpha = 0 with the elevator neutral.  Every number's source is listed
in ``docs/sixdof.md``.

The jitted dynamics read the airframe as a flat float array (:meth:`NavionAirframe.to_array`); the
``P_*`` constants below are its indices.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .atmosphere import G0_M_S2

# Indices into the parameter array handed to the jitted code.
P_MASS = 0
P_S = 1
P_B = 2
P_C = 3
P_JX = 4
P_JY = 5
P_JZ = 6
P_JXZ = 7
P_G = 8
P_CL0 = 9
P_CLA = 10
P_CLQ = 11
P_CLDE = 12
P_CD0 = 13
P_CDA = 14
P_CM0 = 15
P_CMA = 16
P_CMQ = 17
P_CMAD = 18
P_CMDE = 19
P_CYB = 20
P_CYDR = 21
P_CLB = 22
P_CLP = 23
P_CLR = 24
P_CLDA = 25
P_CLDR = 26
P_CNB = 27
P_CNP = 28
P_CNR = 29
P_CNDA = 30
P_CNDR = 31
P_DE_MAX = 32
P_DA_MAX = 33
P_DR_MAX = 34
P_DE_RATE = 35
P_DA_RATE = 36
P_DR_RATE = 37
P_THR_RATE = 38
P_T_MAX = 39
P_AERO_ON = 40
P_THRUST_ON = 41
P_CDMIN = 42
P_CLMIND = 43
P_KIND = 44
N_PARAMS = 45

# Full-scale Navion, SI (Nelson appendix B; docs/sixdof.md section 3 lists the numbers).
_FULL_SCALE = dict(
    mass_kg=1247.0,
    wing_area_m2=17.09,
    span_m=10.18,
    chord_m=1.74,
    Ixx_kg_m2=1420.9,
    Iyy_kg_m2=4067.0,
    Izz_kg_m2=4786.0,
    Ixz_kg_m2=0.0,
)


@dataclass(frozen=True)
class NavionAirframe:
    """Mass, geometry, aerodynamic derivatives, actuators and propulsion of the Navion UAV.

    Defaults are the geometric 1/10-scale Navion.  Angles [rad], rates [rad/s]; aerodynamic
    derivatives are per rad, and rate derivatives are with respect to the non-dimensional rates
    p b / 2V, q c / 2V, r b / 2V and alpha_dot c / 2V.  Lateral-directional derivatives are in
    stability axes.

    Drag is the parabolic polar C_D = C_Dmin + K (C_L - C_L,minD)^2 (:meth:`drag_coefficient`)
    with K = 1 / (pi AR e) (``oswald_e``: Table 1's 1) and C_Dmin, C_L,minD set so that at
    Nelson's reference condition (C_L = CL0 at alpha = 0) it gives Nelson's C_D = CD0 and
    dC_D/dalpha = CD_alpha.  The 6-DOF and ``power.law=airframe`` both use it.

    ``aero_on`` / ``thrust_on`` switch the aerodynamic forces and moments / the thrust off
    (for analytic checks such as free fall).
    """

    mass_kg: float = 1.247
    wing_area_m2: float = 0.1709
    span_m: float = 1.018
    chord_m: float = 0.174
    Ixx_kg_m2: float = 0.014209
    Iyy_kg_m2: float = 0.04067
    Izz_kg_m2: float = 0.04786
    Ixz_kg_m2: float = 0.0
    g_m_s2: float = G0_M_S2

    # Longitudinal (Nelson, Navion).
    CL0: float = 0.41
    CL_alpha: float = 4.44
    CL_q: float = 3.8
    CL_de: float = 0.355
    CD0: float = 0.05
    CD_alpha: float = 0.33
    oswald_e: float = 1.0
    Cm0: float = 0.0
    Cm_alpha: float = -0.683
    Cm_q: float = -9.96
    Cm_alphadot: float = -4.36
    Cm_de: float = -0.923

    # Lateral-directional (Nelson, Navion; Cl_dr = 0.0107, see docs/sixdof.md).
    CY_beta: float = -0.564
    CY_dr: float = 0.157
    Cl_beta: float = -0.074
    Cl_p: float = -0.410
    Cl_r: float = 0.107
    Cl_da: float = -0.134
    Cl_dr: float = 0.0107
    Cn_beta: float = 0.071
    Cn_p: float = -0.0575
    Cn_r: float = -0.125
    Cn_da: float = -0.0035
    Cn_dr: float = -0.072

    # Actuators: deflection limits [rad] and slew-rate limits [rad/s] (throttle: [1/s]).
    elevator_max_rad: float = math.radians(25.0)
    aileron_max_rad: float = math.radians(20.0)
    rudder_max_rad: float = math.radians(25.0)
    elevator_rate_rad_s: float = math.radians(300.0)
    aileron_rate_rad_s: float = math.radians(300.0)
    rudder_rate_rad_s: float = math.radians(300.0)
    throttle_rate_1_s: float = 2.0

    # Propulsion: thrust along body x = throttle [0, 1] x max_thrust_N.
    max_thrust_N: float = 2.7

    # Stall: Nelson's linear lift has none; beyond this angle of attack the wing is taken as
    # stalled (CL0 + CL_alpha * 14 deg = 1.5, about the clean CL_max of a light aircraft).
    alpha_stall_rad: float = math.radians(14.0)

    aero_on: bool = True
    thrust_on: bool = True

    @classmethod
    def full_scale(cls) -> NavionAirframe:
        """The full-scale Navion (Nelson appendix B) with this class's actuators and derivatives.

        ``max_thrust_N`` keeps the 1/10-scale value; scale it with :meth:`scaled` semantics if
        the full-scale airframe is to be flown.
        """
        return cls(**_FULL_SCALE, max_thrust_N=2.7e3)

    def scaled(self, k: float) -> NavionAirframe:
        """Geometric scale by length ratio ``k`` at the same air density.

        Lengths x k, areas x k^2, mass (and thrust, which scales with weight) x k^3,
        inertias x k^5; non-dimensional derivatives are unchanged.
        """
        return dataclasses.replace(
            self,
            mass_kg=self.mass_kg * k**3,
            wing_area_m2=self.wing_area_m2 * k**2,
            span_m=self.span_m * k,
            chord_m=self.chord_m * k,
            Ixx_kg_m2=self.Ixx_kg_m2 * k**5,
            Iyy_kg_m2=self.Iyy_kg_m2 * k**5,
            Izz_kg_m2=self.Izz_kg_m2 * k**5,
            Ixz_kg_m2=self.Ixz_kg_m2 * k**5,
            max_thrust_N=self.max_thrust_N * k**3,
        )

    @classmethod
    def from_vehicle(cls, vehicle) -> NavionAirframe:
        """The 1/10 Navion resized to a ``uavcover.params.Vehicle`` (any object with its fields).

        Mass, wing area, span, C_D0 and Oswald e are the vehicle's.  The chord keeps the
        Navion's ratio to the mean geometric chord S / b; the inertias scale with mass times
        S / S_Navion (radii of gyration that follow the geometric scale sqrt(S)); the maximum
        thrust scales with the mass (the Navion's thrust-to-weight ratio).  The
        non-dimensional derivatives and the actuators stay the Navion's.  The default vehicle
        gives exactly ``NavionAirframe()``.
        """
        base = cls()
        mass_ratio = vehicle.mass_kg / base.mass_kg
        area_ratio = vehicle.wing_area_m2 / base.wing_area_m2
        chord_ratio = (vehicle.wing_area_m2 / vehicle.span_m) / (base.wing_area_m2 / base.span_m)
        inertia = mass_ratio * area_ratio
        return dataclasses.replace(
            base,
            mass_kg=float(vehicle.mass_kg),
            wing_area_m2=float(vehicle.wing_area_m2),
            span_m=float(vehicle.span_m),
            chord_m=base.chord_m * chord_ratio,
            Ixx_kg_m2=base.Ixx_kg_m2 * inertia,
            Iyy_kg_m2=base.Iyy_kg_m2 * inertia,
            Izz_kg_m2=base.Izz_kg_m2 * inertia,
            Ixz_kg_m2=base.Ixz_kg_m2 * inertia,
            CD0=float(vehicle.cd0),
            oswald_e=float(vehicle.oswald_e),
            max_thrust_N=base.max_thrust_N * mass_ratio,
        )

    @property
    def induced_drag_factor(self) -> float:
        """K = 1 / (pi AR e) of the drag polar [-] (0.0525 for the 1/10 Navion)."""
        return 1.0 / (math.pi * self.aspect_ratio * self.oswald_e)

    @property
    def cl_min_drag(self) -> float:
        """C_L,minD: lift coefficient of least drag [-].

        From dC_D/dC_L = 2 K (CL0 - C_L,minD) = CD_alpha / CL_alpha at the reference
        condition: C_L,minD = CL0 - CD_alpha / (2 K CL_alpha) (-0.298 for the Navion).
        """
        return self.CL0 - self.CD_alpha / (2.0 * self.induced_drag_factor * self.CL_alpha)

    @property
    def cd_min(self) -> float:
        """C_Dmin: the polar's least drag coefficient, CD0 - K (CL0 - C_L,minD)^2 [-] (0.0237)."""
        return self.CD0 - self.induced_drag_factor * (self.CL0 - self.cl_min_drag) ** 2

    def drag_coefficient(self, cl):
        """C_D = C_Dmin + K (C_L - C_L,minD)^2 at lift coefficient ``cl`` (float or array)."""
        return self.cd_min + self.induced_drag_factor * (cl - self.cl_min_drag) ** 2

    def with_(self, **changes: float | bool) -> NavionAirframe:
        """A copy with some fields changed (e.g. ``with_(aero_on=False)``)."""
        return dataclasses.replace(self, **changes)

    @property
    def weight_N(self) -> float:
        """Weight m g [N]."""
        return self.mass_kg * self.g_m_s2

    @property
    def aspect_ratio(self) -> float:
        """Aspect ratio b^2 / S [-]."""
        return self.span_m**2 / self.wing_area_m2

    def to_array(self) -> np.ndarray:
        """The parameters as the float64 array the jitted dynamics read (``P_*`` indices)."""
        p = np.zeros(N_PARAMS)
        p[P_MASS] = self.mass_kg
        p[P_S] = self.wing_area_m2
        p[P_B] = self.span_m
        p[P_C] = self.chord_m
        p[P_JX] = self.Ixx_kg_m2
        p[P_JY] = self.Iyy_kg_m2
        p[P_JZ] = self.Izz_kg_m2
        p[P_JXZ] = self.Ixz_kg_m2
        p[P_G] = self.g_m_s2
        p[P_CL0] = self.CL0
        p[P_CLA] = self.CL_alpha
        p[P_CLQ] = self.CL_q
        p[P_CLDE] = self.CL_de
        p[P_CD0] = self.CD0
        p[P_CDA] = self.CD_alpha
        p[P_CM0] = self.Cm0
        p[P_CMA] = self.Cm_alpha
        p[P_CMQ] = self.Cm_q
        p[P_CMAD] = self.Cm_alphadot
        p[P_CMDE] = self.Cm_de
        p[P_CYB] = self.CY_beta
        p[P_CYDR] = self.CY_dr
        p[P_CLB] = self.Cl_beta
        p[P_CLP] = self.Cl_p
        p[P_CLR] = self.Cl_r
        p[P_CLDA] = self.Cl_da
        p[P_CLDR] = self.Cl_dr
        p[P_CNB] = self.Cn_beta
        p[P_CNP] = self.Cn_p
        p[P_CNR] = self.Cn_r
        p[P_CNDA] = self.Cn_da
        p[P_CNDR] = self.Cn_dr
        p[P_DE_MAX] = self.elevator_max_rad
        p[P_DA_MAX] = self.aileron_max_rad
        p[P_DR_MAX] = self.rudder_max_rad
        p[P_DE_RATE] = self.elevator_rate_rad_s
        p[P_DA_RATE] = self.aileron_rate_rad_s
        p[P_DR_RATE] = self.rudder_rate_rad_s
        p[P_THR_RATE] = self.throttle_rate_1_s
        p[P_T_MAX] = self.max_thrust_N
        p[P_AERO_ON] = 1.0 if self.aero_on else 0.0
        p[P_THRUST_ON] = 1.0 if self.thrust_on else 0.0
        p[P_CDMIN] = self.cd_min
        p[P_CLMIND] = self.cl_min_drag
        p[P_KIND] = self.induced_drag_factor
        return p
