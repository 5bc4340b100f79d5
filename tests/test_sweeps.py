"""Sweeps through Hydra's launchers: every experiment runs, rows, cache, failures, determinism."""

import json

import pandas as pd
import pytest
from conftest import run_cli

EXPERIMENTS = {
    "fig10_11": 1,
    "fig12": 3,
    "fig13": 2,
    "fig14_15": 2,
    "exit_reserve": 2,
    "airframe_power": 4,
}
"""Distinct runs per tau of each experiment."""

TINY = ["tau=2,3", "mission.max_steps=2"]


def sweep(tmp_path, *args, sim="sixdof"):
    return run_cli(
        [
            "-m",
            *args,
            f"sim={sim}",
            f"results_dir={tmp_path / 'results'}",
            f"hydra.sweep.dir={tmp_path / 'multirun'}",
        ],
        tmp_path,
    )


def read(tmp_path, experiment) -> pd.DataFrame:
    return pd.read_csv(tmp_path / "results" / f"{experiment}.csv")


@pytest.mark.parametrize("experiment", list(EXPERIMENTS))
def test_every_experiment_runs_end_to_end(tmp_path, experiment):
    proc = sweep(tmp_path, f"experiment={experiment}", *TINY)
    assert proc.returncode == 0, proc.stderr[-2000:]
    frame = read(tmp_path, experiment)
    assert len(frame) == 2 * EXPERIMENTS[experiment]
    assert set(frame["status"]) == {"ok"}
    assert set(frame["tau_s"]) == {2.0, 3.0}
    assert (frame["sim"] == "sixdof").all()
    for run_dir in frame["run_dir"]:
        summary = json.loads((tmp_path / run_dir / "summary.json").read_text())
        assert summary["steps"] == 2 and summary["sim"] == "sixdof"
    assert f"[{experiment}] {2 * EXPERIMENTS[experiment]} ok, 0 failed" in proc.stderr


def test_a_failing_run_is_recorded_and_the_others_finish(tmp_path):
    proc = sweep(
        tmp_path, "experiment=fig10_11", "tau=2,-1,3", "mission.max_steps=2", sim="kinematic"
    )
    assert proc.returncode == 1
    assert "failed" in proc.stderr.splitlines()[-1] and "tau=-1" in proc.stderr.splitlines()[-1]
    frame = read(tmp_path, "fig10_11")
    assert sorted(frame["status"]) == ["failed", "ok", "ok"]
    bad = frame[frame["status"] == "failed"].iloc[0]
    assert "tau" in bad["error"] and bad["tau_s"] == -1


def test_a_second_sweep_flies_nothing_and_writes_the_same_rows(tmp_path):
    first = sweep(tmp_path, "experiment=fig13", *TINY, sim="kinematic")
    rows1 = read(tmp_path, "fig13")
    second = sweep(tmp_path, "experiment=fig13", *TINY, sim="kinematic")
    rows2 = read(tmp_path, "fig13")
    assert first.returncode == second.returncode == 0
    assert second.stderr.count(": cached)") == 4 and first.stderr.count(": cached)") == 0
    pd.testing.assert_frame_equal(rows1, rows2)


def test_two_runs_of_the_same_config_give_identical_rows(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    for where in (a, b):
        assert sweep(where, "experiment=fig14_15", *TINY).returncode == 0
    ra, rb = read(a, "fig14_15"), read(b, "fig14_15")
    drop = ["wall_time_s", "run_dir"]
    pd.testing.assert_frame_equal(ra.drop(columns=drop), rb.drop(columns=drop))


def test_sweep_through_submitit_local(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    proc = sweep(
        tmp_path,
        "experiment=fig13",
        "tau=2",
        "mission.max_steps=2",
        "hydra/launcher=submitit_local",
        sim="kinematic",
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    frame = read(tmp_path, "fig13")
    assert len(frame) == 2 and set(frame["status"]) == {"ok"}
