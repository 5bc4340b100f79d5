"""Shared fixtures: the paper's scenario, composed configs, and a runner for the command."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from uavcover.cli import CONF_DIR
from uavcover.config import build_scenario, register_configs
from uavcover.params import PlannerSettings, RhcSettings, Scenario

REPO = Path(__file__).resolve().parent.parent

GROUPS = {  # the formulation's config groups and their options: 32 combinations
    "turn_rates": ["range", "discrete"],
    "cost": ["decision", "no_decision"],
    "constraint": ["energy", "time"],
    "power": ["maneuver", "constant"],
    "sim": ["kinematic", "sixdof"],
}


@pytest.fixture
def paper() -> Scenario:
    """The paper's scenario with its defaults (tau = 6 s, range, decision, energy, maneuver)."""
    return Scenario()


RHC_FIELDS = set(RhcSettings.__dataclass_fields__)


def scenario_with(**settings) -> Scenario:
    """The paper's scenario with some planner settings changed (the receding horizon's own,
    ``RhcSettings``, and the shared ones, ``PlannerSettings``, by name)."""
    rhc = RhcSettings(**{k: v for k, v in settings.items() if k in RHC_FIELDS})
    shared = {k: v for k, v in settings.items() if k not in RHC_FIELDS}
    return Scenario(settings=PlannerSettings(rhc=rhc, **shared))


def compose_config(overrides: list[str] | tuple[str, ...] = ()):
    """Compose conf/ with Hydra overrides, as the command would."""
    register_configs()
    with initialize_config_dir(config_dir=CONF_DIR, version_base=None):
        return compose(config_name="config", overrides=list(overrides))


def compose_scenario(overrides=()) -> Scenario:
    return build_scenario(compose_config(overrides))


def run_cli(args: list[str], cwd: Path, **extra_env: str) -> subprocess.CompletedProcess:
    """Run the ``uavcover`` command in a subprocess, as a user would (with ``extra_env``
    added to the environment)."""
    env = {k: v for k, v in os.environ.items() if k != "HYDRA_FULL_ERROR"}
    env.update(extra_env)
    return subprocess.run(
        [sys.executable, "-m", "uavcover.cli", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def run_in_process(args: list[str], cwd: Path, **extra_env: str) -> subprocess.CompletedProcess:
    """``run_cli`` without a new interpreter: the command's ``main`` called in this process,
    its exit status, stdout and stderr returned the same way. For refusals and short
    flights, where starting a process (0.7-1.4 s: the interpreter, the imports, numba's
    cache) is most of the test; what only a process shows (a sweep and its workers, the
    command's own start) keeps ``run_cli``, and tests/test_cli.py runs refusals both ways.
    The working folder, the environment, ``sys.argv``, the root logger and Hydra's global
    state are put back after; an exception that escapes ``main`` becomes status 1 with its
    traceback on stderr, as Python would print it."""
    import contextlib
    import io
    import logging
    import traceback

    from hydra.core.global_hydra import GlobalHydra

    from uavcover.cli import main
    from uavcover.sweep import LAST_SWEEP

    out, err = io.StringIO(), io.StringIO()
    env, argv, folder = dict(os.environ), list(sys.argv), os.getcwd()
    root = logging.getLogger()
    handlers, level = list(root.handlers), root.level
    os.environ.pop("HYDRA_FULL_ERROR", None)
    os.environ.update(extra_env)
    sys.argv = ["uavcover"]
    LAST_SWEEP.clear()
    status = 0
    try:
        os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                main(list(args))
            except SystemExit as ex:  # as the interpreter ends: None is 0, a message is 1
                status = ex.code if isinstance(ex.code, int) else int(ex.code is not None)
                if ex.code is not None and not isinstance(ex.code, int):
                    err.write(f"{ex.code}\n")
            except Exception:  # noqa: BLE001 (what the interpreter would print and exit 1 on)
                err.write(traceback.format_exc())
                status = 1
    finally:
        os.chdir(folder)
        sys.argv = argv
        os.environ.clear()
        os.environ.update(env)
        for handler in root.handlers:
            if handler not in handlers:
                handler.close()
        root.handlers[:] = handlers
        root.setLevel(level)
        GlobalHydra.instance().clear()
        LAST_SWEEP.clear()
    return subprocess.CompletedProcess(["uavcover", *args], status, out.getvalue(), err.getvalue())


WARM_UP = (
    ["sim=sixdof", "mission.max_steps=2"],
    ["sim=sixdof", "mission.max_steps=2", "wind=dryden", "wind.speed_m_s=3"],
    ["sim=kinematic", "mission.max_steps=2", "region=field_no_fly", "planner=boustrophedon"],
)
"""Short missions that compile numba's kernels (the 6-DOF in calm air and in turbulence, the
row scorer, the roll paths) before the tests start."""


def pytest_configure(config) -> None:
    """Fill numba's on-disk cache once, in the controller, before xdist starts its workers.
    In a fresh clone the cache is empty, and otherwise each worker, and each command a test
    runs in a subprocess while the cache is still empty, compiles every kernel itself
    (~28 s of one core each); with the cache filled they load it (~2 s)."""
    if hasattr(config, "workerinput"):  # an xdist worker: the controller warmed it
        return
    import numba

    import uavcover.sixdof  # noqa: F401 (sets numba's cache folder, keyed on the source)
    from uavcover.cli import run_mission_from_config

    cache = Path(numba.config.CACHE_DIR)
    if any(cache.rglob("sim._fly_kernel-*.nbi")) and any(cache.rglob("rowcover._new_area-*.nbi")):
        return  # filled for this source already (numba checks each entry's file itself)

    for overrides in WARM_UP:
        run_mission_from_config(compose_config(overrides))
