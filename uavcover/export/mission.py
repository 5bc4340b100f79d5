"""From a flown mission to what the export files hold: the route, its fence, the verdict.

``build_mission`` thins the path to fly, lays the route over it (:mod:`.route`), grows
the inclusion fence to hold the route, the expected flight and the flown samples with
``export.fence_margin_m`` (:mod:`.fence`), checks it (``FenceError`` if not: a bug) and
says how the mission ends. No files are written here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from .fence import check_fence, excursion_m, fence_report, inclusion_fence, sample_points
from .route import Route, build_route


@dataclass(frozen=True)
class Mission:
    """The route [m], the inclusion fence [m], the fence's figures and the plan's
    ``uavcover`` metadata, and the warnings (one line each) a pilot should see."""

    route: Route
    fence: BaseGeometry
    report: dict
    meta: dict
    warnings: tuple[str, ...]


def waypoints(x: np.ndarray, y: np.ndarray, tolerance_m: float) -> np.ndarray:
    """Douglas-Peucker thinning of a path: every sample is within ``tolerance_m`` of the result."""
    line = shapely.LineString(np.column_stack([x, y]))
    return shapely.get_coordinates(line.simplify(tolerance_m, preserve_topology=False))


def turn_radius_m(summary: dict) -> float:
    """The radius of the turns the planner flies, v / omega at its bound [m] (the loiters')."""
    omega = summary.get("omega_bound_rad_s") or summary.get("omega_max_rad_s")
    return float(summary["speed_m_s"]) / float(omega)


def end_note(summary: dict, end: str) -> str | None:
    """One line when the mission did not end at its exit (None when it did)."""
    if summary.get("end_reason") == "exit":
        return None
    where = "lands at the path's end" if end == "land" else "returns home from the path's end"
    return (
        f"the mission ended by {summary.get('end_reason')} "
        f"{float(summary.get('exit_distance_m', 0.0)):.0f} m from the exit, not at it; "
        f"mission.plan {where}"
    )


def build_mission(
    path_xy: np.ndarray,
    flown_xy: np.ndarray,
    region: BaseGeometry,
    no_fly: BaseGeometry,
    summary: dict,
    export: dict,
) -> Mission:
    """The mission over ``path_xy`` (the path to fly [m]) with the flown samples
    ``flown_xy`` [m], for the ``export`` settings (``altitude_m``, ``waypoint_tolerance_m``,
    ``end``, ``fence_margin_m``)."""
    altitude = float(export["altitude_m"])
    margin = float(export["fence_margin_m"])
    end = str(export["end"])
    wps = waypoints(path_xy[:, 0], path_xy[:, 1], float(export["waypoint_tolerance_m"]))
    trigger = summary.get("trigger_distance_m")  # a camera's (sensor=camera), else absent
    zone_margin = float(summary.get("no_fly_margin_m") or 0.0)  # the planners' margin
    route = build_route(wps, altitude, turn_radius_m(summary), end, trigger, no_fly, zone_margin)
    base = shapely.unary_union([region, no_fly]) if not no_fly.is_empty else region
    legs = route.legs()
    flight = np.vstack([sample_points([legs, *route.expected_flight]), flown_xy])
    excursion = excursion_m(base, flight)  # once: the fence and its figures share it
    fence = inclusion_fence(base, excursion, margin)
    report = fence_report(fence, no_fly, legs, flight, flown_xy, margin)
    check_fence(report)
    warnings = []
    note = end_note(summary, end)
    if note:
        warnings.append(note)
    if report["legs_in_no_fly_m"] > 0:
        warnings.append(
            f"mission.plan's legs cross a no-fly zone for {report['legs_in_no_fly_m']:.0f} m "
            "(the climb-out, the glide or the way home); fly it with care or choose export.end"
        )
    meta = {
        "end": end,
        "end_reason": summary.get("end_reason"),
        "reached_exit": summary.get("end_reason") == "exit",
        "exit_distance_m": summary.get("exit_distance_m"),
        "note": note,
        "fence": {
            "growth_m": round(excursion + margin, 2),
            **{k: round(v, 2) if isinstance(v, float) else v for k, v in report.items()},
        },
    }
    return Mission(route, fence, report, meta, tuple(warnings))
