"""The performance index J = A S + C of eq. (7), with A of eq. (8), S of eqs. (9)-(10) and
C of eqs. (11)-(12). Lower is better. Each piece is a small factory returning a callable,
so a formulation (decision term or not, energy or time) is chosen once, not per call.

Where the paper does not close, the readings 4, 5 and 8 of docs/reproduction.md are used:
eq. (8)'s second case is the *distance* to the centroid of the uncovered area; while S = 0
the distance from the candidate's end to the exit is added so that J steers home; a
candidate ending outside the region costs more than any inside one.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

EPSILON = 1e-6
"""epsilon of eq. (11), also used in eq. (12) so that C stays finite at zero remaining."""

OVERRUN_COST = 1.0e7
"""Finite stand-in for C = infinity (eqs. 11-12): the step would overrun the budget."""

OUTSIDE_COST = 1.0e9
"""Cost floor of a candidate that ends outside the region (eqs. 6a-6b; docs/reproduction.md,
reading 8)."""

NO_FLY_COST = 1.0e11
"""Cost floor of a candidate that enters a no-fly zone or ends too close to one to turn away."""


@dataclass(frozen=True)
class Outcome:
    """What one candidate turn rate leads to at the end of its step.

    Attributes
    ----------
    new_area_m2 : area newly covered, |Y(z(k)) n Omega(k-1)| [m^2].
    end_xy : end position [m].
    remaining : budget left at the end, energy [J] or time [s].
    reserve : budget needed to reach the exit from the end, P_required t_exit [J] or t_safe [s].
    exit_distance_m : distance from the end to the exit [m].
    outside_m : distance of the end outside the region, 0 inside [m].
    no_fly_m : how far the candidate breaks the no-fly constraint: the length of its path
        inside the keep-out (the zones grown by the margin) and of the better of the full
        turns at the bound from its end, 0 when it is feasible [m].
    arrival : while homing, the fraction of the step flown when the path reaches the
        exit's capture circle, where the mission ends, in (0, 1]; 0 when it does not. The
        end, budget and exit distance are then those at arrival [-].
    """

    new_area_m2: float
    end_xy: tuple[float, float]
    remaining: float
    reserve: float
    exit_distance_m: float
    outside_m: float
    no_fly_m: float = 0.0
    arrival: float = 0.0


AreaTerm = Callable[[Outcome, "tuple[float, float] | None"], float]


def area_term(decision: bool, min_new_area_m2: float = 1.0, flat_cost: float = 1.0e3) -> AreaTerm:
    """A(z(k), Omega(k-1)) of eq. (8).

    With ``decision`` a candidate that covers new area costs 1 / new area, one that covers
    none costs its distance to the centroid of the uncovered area (the text's reading).
    Without it, a candidate that covers nothing costs the constant ``flat_cost``.
    """

    def with_decision(o: Outcome, centroid: tuple[float, float] | None) -> float:
        if o.new_area_m2 > min_new_area_m2:
            return 1.0 / o.new_area_m2
        if centroid is None:
            return flat_cost
        return math.hypot(o.end_xy[0] - centroid[0], o.end_xy[1] - centroid[1])

    def without_decision(o: Outcome, centroid: tuple[float, float] | None) -> float:
        return 1.0 / o.new_area_m2 if o.new_area_m2 > min_new_area_m2 else flat_cost

    return with_decision if decision else without_decision


def priority(remaining: float, reserve: float) -> float:
    """S of eqs. (9)-(10): 1 while the budget left exceeds what reaching the exit needs, else 0."""
    return 1.0 if remaining > reserve else 0.0


def terminal(remaining: float, reserve: float) -> float:
    """C of eqs. (11)-(12): 0, 1 / (remaining + eps), or (a finite) infinity on overrun."""
    if remaining > reserve:
        return 0.0
    if remaining >= 0.0:
        return 1.0 / (remaining + EPSILON)
    return OVERRUN_COST


def performance_index(area: AreaTerm) -> Callable[[Outcome, tuple[float, float] | None], float]:
    """J = A S + C, eq. (7), with the homing term while S = 0, the boundary of (6a)-(6b)
    and no-fly zones as a hard constraint (costlier than anything else).

    A candidate that arrives at the exit costs its distance from it at arrival (within the
    capture radius) times the fraction of the step it took: the sooner the better, and less
    than any homing candidate that does not arrive (its distance is larger), wherever its
    step would have ended (outside the region, say, past an exit on the boundary).
    """

    def j(o: Outcome, centroid: tuple[float, float] | None) -> float:
        if o.no_fly_m > 0.0:
            return NO_FLY_COST + o.no_fly_m
        if o.arrival > 0.0:
            return o.arrival * o.exit_distance_m
        if o.outside_m > 0.0:
            return OUTSIDE_COST + o.outside_m
        s = priority(o.remaining, o.reserve)
        cost = terminal(o.remaining, o.reserve)
        if s > 0.0:
            return area(o, centroid) * s + cost
        return cost + o.exit_distance_m

    return j
