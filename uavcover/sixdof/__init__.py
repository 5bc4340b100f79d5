"""6-DOF nonlinear model of the paper's UAV (a geometric 1/10-scale Navion) with its autopilots.

Paper Section 4: Box 1 equations (:mod:`.dynamics`), ISA atmosphere (:mod:`.atmosphere`), the
airframe (:mod:`.airframe`), trim (:mod:`.trim`), linear modes (:mod:`.linear`), the altitude,
velocity and heading holds (:mod:`.autopilot`) and the executor the planner flies
(:class:`SixDofAircraft`, :mod:`.sim`).  See ``docs/sixdof.md``.
"""

import hashlib as _hashlib
import os as _os
from pathlib import Path as _Path

import numba as _numba


def _source_keyed_cache_dir() -> str:
    """numba's cache checks only the file of each cached function, so an edit to a module it
    calls (say dynamics.py under sim.py's loop) would reuse stale machine code. Keying the
    cache folder on all of this package's source makes any edit start a fresh cache."""
    here = _Path(__file__).resolve().parent
    digest = _hashlib.sha256()
    for path in sorted(here.glob("*.py")):
        digest.update(path.read_bytes())
    return str(here / "__pycache__" / f"numba-{digest.hexdigest()[:12]}")


if not _os.environ.get("NUMBA_CACHE_DIR"):  # a user's own setting wins
    _numba.config.CACHE_DIR = _source_keyed_cache_dir()

from .airframe import NavionAirframe
from .atmosphere import G0_M_S2, isa_density
from .design import design_autopilot
from .dynamics import CONTROL_NAMES, STATE_NAMES, air_data, derivatives, rk4_step, simulate
from .linear import Mode, identify_modes, jacobians, mode_table, modes, split
from .longitudinal import altitude_bandwidth
from .sim import OUTPUT_KEYS, SixDofAircraft
from .spec import AutopilotDesign, DesignSpec, place_structured
from .trim import TrimPoint, trim_level, turn_trim, turn_trim_table

__all__ = [
    "CONTROL_NAMES",
    "G0_M_S2",
    "OUTPUT_KEYS",
    "STATE_NAMES",
    "AutopilotDesign",
    "DesignSpec",
    "Mode",
    "NavionAirframe",
    "SixDofAircraft",
    "TrimPoint",
    "air_data",
    "altitude_bandwidth",
    "derivatives",
    "design_autopilot",
    "identify_modes",
    "isa_density",
    "jacobians",
    "mode_table",
    "modes",
    "place_structured",
    "rk4_step",
    "simulate",
    "split",
    "trim_level",
    "turn_trim",
    "turn_trim_table",
]
