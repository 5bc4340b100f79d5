"""Issue 9, item 6: JSBSim's c172x output (JSBout172B.csv) stays out of the working tree."""

import importlib.util

import pytest
from conftest import REPO


def test_no_jsbsim_output_in_the_repository():
    assert not list(REPO.glob("JSBout*.csv"))


def test_the_bench_leaves_no_jsbsim_output_in_the_working_directory(tmp_path, monkeypatch):
    pytest.importorskip("jsbsim")
    spec = importlib.util.spec_from_file_location(
        "bench_sixdof", REPO / "experiments" / "bench_sixdof.py"
    )
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    monkeypatch.setattr(bench, "MISSION_S", 10.0)
    monkeypatch.chdir(tmp_path)
    assert bench.jsbsim_wall_s() > 0
    assert list(tmp_path.iterdir()) == []
