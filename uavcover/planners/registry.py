"""The planners by name: every module of this package that defines ``PLANNER``.

``planner=<name>`` picks ``PLANNER.name == <name>`` (and ``conf/planner/<name>.yaml`` holds
its keys); ``make_planner`` builds it for a mission. ``rhc``, the paper's, comes first, the
others in the order of their module names.
"""

from __future__ import annotations

import importlib
import pkgutil
from functools import cache
from pathlib import Path

from ..coverage import CoverageMap
from ..kinematics import TurnModel
from ..params import ParameterError, Scenario
from .base import PlannerSpec, StepPlanner


@cache
def registry() -> dict[str, PlannerSpec]:
    """Every planner of the package, by name."""
    found: dict[str, PlannerSpec] = {}
    for info in sorted(pkgutil.iter_modules([str(Path(__file__).parent)]), key=lambda m: m.name):
        module = importlib.import_module(f"{__package__}.{info.name}")
        spec = module.__dict__.get("PLANNER")
        if isinstance(spec, PlannerSpec):
            found[spec.name] = spec
    default = {n: found.pop(n) for n in ("rhc",) if n in found}
    return {**default, **found}


def names() -> tuple[str, ...]:
    """The ``planner=`` options."""
    return tuple(registry())


def get(name: str) -> PlannerSpec:
    """The planner ``name``; ``ParameterError`` listing the allowed ones if there is none."""
    spec = registry().get(name)
    if spec is None:
        raise ParameterError(f"planner={name!r}: must be one of {', '.join(names())}")
    return spec


def settings_from_conf(name: str, node: dict):
    """The planner's own settings from the ``planner`` group's keys (None if it has none)."""
    spec = get(name)
    return None if spec.settings is None else spec.settings.from_conf(node)


def make_planner(
    scenario: Scenario, coverage: CoverageMap, turn_model: TurnModel | None = None
) -> StepPlanner:
    """The step planner of ``planner=``, predicting with ``turn_model`` (the executor's)."""
    s = scenario.settings
    spec = get(s.planner)
    if spec.settings is not None and not isinstance(s.options, spec.settings):
        raise ParameterError(
            f"planner={s.planner}: PlannerSettings.options must be its settings, a "
            f"{spec.settings.__name__}, not {type(s.options).__name__}"
        )
    return spec.build(scenario, coverage, turn_model)


__all__ = ["get", "make_planner", "names", "registry", "settings_from_conf"]
