"""experiments/bench_sweeps.py's split of a sweep's wall time (issue 11): the start-up, paid
once whatever the number of jobs, and the flying span the jobs share."""

import importlib.util
import os

import pytest
from conftest import REPO

from uavcover.sweep import SweepState


def bench():
    spec = importlib.util.spec_from_file_location(
        "bench_sweeps", REPO / "experiments" / "bench_sweeps.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_sweep_splits_into_its_start_up_and_the_span_from_its_first_start_to_its_last_row(
    tmp_path,
):
    state = SweepState(tmp_path)
    state.start({"experiment": "x", "swept": [], "jobs": 3})
    for num, t in ((1, 1012.0), (0, 1010.5), (2, 1013.0)):  # not in start order
        state._append(state.started_path, {"job": num, "pid": 7, "t": t})
    state.append_row({"job": 0})
    os.utime(state.rows_path, (1030.0, 1030.0))  # the last row written at 1030 s

    startup, span = bench().flying(tmp_path, launched=1000.0)

    assert startup == pytest.approx(10.5)
    assert span == pytest.approx(19.5)
