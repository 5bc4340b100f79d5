"""The planner interface: the registry, the one-way imports, and docs/planners.md's example."""

import ast
import re
from pathlib import Path

import pytest
from conftest import REPO, compose_scenario

from uavcover.mission import run_mission
from uavcover.params import ParameterError, PlannerSettings, Scenario
from uavcover.planners import registry
from uavcover.planners.survey import SurveySettings

PLANNERS_DIR = REPO / "uavcover" / "planners"


def test_every_planner_has_a_module_and_a_yaml():
    assert registry.names() == ("rhc", "boustrophedon", "spiral")
    yamls = {p.stem for p in (REPO / "conf" / "planner").glob("*.yaml")}
    assert yamls == set(registry.names())


def test_an_unknown_planner_is_one_line_listing_the_allowed_ones():
    with pytest.raises(ParameterError, match=r"^planner='zigzag': must be one of rhc, "):
        registry.get("zigzag")
    with pytest.raises(ParameterError, match="SurveySettings"):
        s = Scenario(settings=PlannerSettings(planner="spiral"))
        run_mission(s)


def test_settings_are_split_per_planner():
    s = compose_scenario(["planner=boustrophedon", "planner.sweep_angle_deg=30"])
    assert s.settings.options == SurveySettings(sweep_angle_deg=30.0)
    assert s.step_s == 0.5
    assert compose_scenario([]).settings.options is None
    assert compose_scenario(["tau=4"]).step_s == 4.0


def _imports(path: Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            out.add("." * node.level + (node.module or ""))
    return out


def test_planners_import_only_the_core_modules():
    upward = {"..mission", "..planner", "..cli", "..config", "..sweep", "..result"}
    for path in PLANNERS_DIR.glob("*.py"):
        assert not _imports(path) & upward, path.name


def test_the_documented_example_planner_flies_to_the_exit():
    text = (REPO / "docs" / "planners.md").read_text()
    code = re.search(r"`uavcover/planners/straight.py`:\n\n```python\n(.*?)```", text, re.S)
    module = {"__name__": "uavcover.planners.straight", "__package__": "uavcover.planners"}
    exec(compile(code.group(1), "straight.py", "exec"), module)
    scenario = Scenario()
    result = run_mission(scenario, planner=module["StraightPlanner"](scenario, None))
    assert result.end_reason == "exit"
    assert module["PLANNER"].name == "straight"
