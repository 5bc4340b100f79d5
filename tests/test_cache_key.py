"""The run cache's key: what decides a run's outcome changes it, what does not leaves it."""

import json
import os

import pytest
from conftest import compose_config

from uavcover.cache import run_key
from uavcover.config import build_scenario

SIM = {"kind": "kinematic"}


def key(*overrides: str) -> str:
    return run_key(build_scenario(compose_config(list(overrides))), SIM)


def test_the_rate_bound_matters_to_a_survey_planner_even_with_discrete_rates():
    # the survey planners turn at the range's bound whatever turn_rates says
    a = key("planner=spiral", "turn_rates=discrete", "turn_rates.bound_rad_s=0.3142")
    b = key("planner=spiral", "turn_rates=discrete", "turn_rates.bound_rad_s=0.2")
    assert a != b


def test_the_rate_bound_does_not_matter_to_rhc_over_a_discrete_set():
    a = key("turn_rates=discrete", "turn_rates.bound_rad_s=0.3142")
    b = key("turn_rates=discrete", "turn_rates.bound_rad_s=0.2")
    assert a == b
    assert a != key("turn_rates=discrete", "tau=4")


def test_a_run_is_keyed_by_the_numerical_libraries_it_runs_on(monkeypatch):
    # a chaotic mission moves with a last-digit difference: another numpy is another run
    import uavcover.cache as cache

    before = key()
    stack = {**cache.numeric_stack(), "numpy": "0.0.0"}
    monkeypatch.setattr(cache, "numeric_stack", lambda: stack)
    assert key() != before


def test_the_venv_runs_the_versions_the_committed_results_were_computed_with():
    """``make venv`` installs with constraints.txt: the committed results' run keys hold
    only on those versions (a different venv re-flies every run)."""
    from pathlib import Path

    from uavcover.cache import NUMERIC_LIBRARIES, numeric_stack

    pins = {}
    for line in (Path(__file__).parent.parent / "constraints.txt").read_text().splitlines():
        if "==" in line and not line.startswith("#"):
            name, version = line.split("==")
            pins[name.strip().lower()] = version.strip()
    stack = numeric_stack()
    for name in NUMERIC_LIBRARIES:
        assert stack[name] == pins[name], f"{name} {stack[name]} here, {pins[name]} pinned"


def test_the_arithmetic_is_pinned_where_it_can_be():
    """On an x86-64 machine with AVX2, importing uavcover before numpy pins OpenBLAS's
    kernels and numpy's SIMD (``arithmetic``): a machine with AVX-512 then computes what an
    AVX2 one does, and the run keys say so. Checked in a fresh process, as a run starts."""
    import subprocess
    import sys

    from uavcover import arithmetic

    code = (
        "import uavcover, os, json; from uavcover import arithmetic as a; "
        "print(json.dumps([a.state(), os.environ.get('OPENBLAS_CORETYPE'), "
        "os.environ.get('NPY_DISABLE_CPU_FEATURES')]))"
    )
    env = {k: v for k, v in os.environ.items() if k not in arithmetic.PINS}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    state, core, disabled = json.loads(out.stdout)
    if not (arithmetic.platform.machine() in ("x86_64", "AMD64") and arithmetic._has_avx2()):
        pytest.skip("not an x86-64 machine with AVX2: the arithmetic is not pinned")
    assert (core, disabled) == (arithmetic.OPENBLAS_CORE, arithmetic.NUMPY_DISABLED)
    assert set(state["openblas"].split(",")) == {arithmetic.OPENBLAS_CORE}
    assert state["numpy_simd"] == "AVX2"
