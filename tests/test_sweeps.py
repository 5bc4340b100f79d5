"""Sweeps through Hydra's launchers: every experiment runs, rows, cache, failures, determinism."""

import json
import os
import subprocess
import sys

import pandas as pd
import pytest
from conftest import REPO, compose_config, run_cli

from uavcover.cache import RUN_FILES, RunCache
from uavcover.config import build_scenario

sys.path.insert(0, str(REPO / "experiments"))

EXPERIMENTS = {
    "fig10_11": 1,
    "fig12": 3,
    "fig13": 2,
    "fig14_15": 2,
    "exit_reserve": 2,
    "airframe_power": 4,
    "baselines": 6,
    "fields": 3,
    "wind": 2,
    "wind_safety": 3,
}
"""Distinct runs per tau of each experiment (with ``NARROWER``'s overrides)."""
NARROWER = {
    "baselines": ["region=paper_square,field_no_fly"],
    "fields": ["region=de_rye_strip"],
    "wind": [
        "region=paper_square",
        "planner=rhc",
        "wind.speed_m_s=4",
        "wind.from_deg=90",
        "wind.intensity=moderate",
        "wind.seed=0",
    ],
    "wind_safety": ["region=paper_square", "wind.from_deg=270"],
}
"""Overrides that keep an experiment's test short: two of the four baselines regions, one of
the 13 fields (3 planners x 13 fields = 39 jobs in the full sweep)."""
CONFIGS = sorted(p.stem for p in (REPO / "conf" / "experiment").glob("*.yaml"))

TINY = ["tau=2,3", "mission.max_steps=2", "scenario.count=1"]
"""Two tau, two steps, the paper's scenario only (the figures' sweeps fly 30 of each job)."""
EARLY = 3
"""Exit status of a sweep whose runs stop at mission.max_steps (a warning, files written)."""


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


def test_every_experiment_config_is_tested():
    assert sorted(EXPERIMENTS) == CONFIGS  # a new conf/experiment/*.yaml needs its count here


QUICK = ("fig10_11",)
"""Experiments flown end to end by ``make test``; the others are ``slow`` (make test-all)."""


@pytest.mark.parametrize("experiment", CONFIGS)
def test_every_experiment_config_composes_and_builds_its_jobs(experiment):
    # what the sweeper checks before anything flies, for the first job of each config
    cfg = compose_config([f"experiment={experiment}"])
    scenario = build_scenario(cfg)
    assert cfg.experiment_name == experiment and scenario.scenario_index == 0
    assert cfg.plot is False  # no per-run PNG in the figures' sweeps


@pytest.mark.parametrize(
    "experiment",
    [e if e in QUICK else pytest.param(e, marks=pytest.mark.slow) for e in CONFIGS],
)
def test_every_experiment_runs_end_to_end(tmp_path, experiment):
    proc = sweep(tmp_path, f"experiment={experiment}", *TINY, *NARROWER.get(experiment, []))
    assert proc.returncode == EARLY, proc.stderr[-2000:]
    frame = read(tmp_path, experiment)
    assert len(frame) == 2 * EXPERIMENTS[experiment]
    assert set(frame["status"]) == {"ok"}
    assert set(frame["tau_s"]) == {2.0, 3.0}
    assert (frame["sim"] == "sixdof").all()
    for run_dir in frame["run_dir"]:
        summary = json.loads((tmp_path / run_dir / "summary.json").read_text())
        assert summary["steps"] == 2 and summary["sim"] == "sixdof"
    assert f"[{experiment}] {2 * EXPERIMENTS[experiment]} ok, 0 failed" in proc.stderr


@pytest.mark.slow  # a CLI sweep of 3 scenarios (7 s); make test draws them (test_scenarios)
def test_a_sweep_flies_every_scenario_of_every_job(tmp_path):
    proc = sweep(
        tmp_path,
        "experiment=fig13",
        "tau=2",
        "mission.max_steps=2",
        "scenario.count=3",
        sim="kinematic",
    )
    assert proc.returncode == EARLY, proc.stderr[-2000:]
    frame = read(tmp_path, "fig13")
    assert len(frame) == 2 * 3  # two costs x three scenarios
    assert sorted(frame["scenario_index"]) == [0, 0, 1, 1, 2, 2]
    paper = frame[frame["scenario_index"] == 0]
    assert (paper["entry_x_m"] == 10.0).all() and (paper["entry_y_m"] == 10.0).all()
    # both costs fly the same drawn entry of a scenario: the pairs the claims compare
    entries = frame.groupby("scenario_index")[["entry_x_m", "entry_y_m", "entry_heading_deg"]]
    assert (entries.nunique() == 1).all().all()
    drawn = frame.drop_duplicates("scenario_index")[["entry_x_m", "entry_y_m"]]
    assert len(drawn.drop_duplicates()) == 3  # three different entries


@pytest.mark.slow  # a CLI sweep (6 s): make test-all runs it, make test stays near 2 min
def test_the_exported_example_run_is_the_paper_scenarios(tmp_path):
    # Figs. 10-11 draw the exported tau = 6 s run: of the 3 scenarios flown there, scenario 0
    proc = sweep(
        tmp_path,
        "experiment=fig10_11",
        "tau=6",
        "mission.max_steps=2",
        "scenario.count=3",
        sim="kinematic",
    )
    assert proc.returncode == EARLY, proc.stderr[-2000:]
    assert sorted(read(tmp_path, "fig10_11")["scenario_index"]) == [0, 1, 2]
    summary = json.loads((tmp_path / "results" / "fig10_11_tau6_summary.json").read_text())
    assert summary["scenario_index"] == 0
    assert (summary["entry_x_m"], summary["entry_y_m"], summary["entry_heading_deg"]) == (
        10.0,
        10.0,
        45.0,
    )


def test_a_failing_run_is_recorded_and_the_others_finish(tmp_path):
    proc = sweep(
        tmp_path,
        "experiment=fig10_11",
        "tau=2,-1,3",
        "mission.max_steps=2",
        "scenario.count=1",
        sim="kinematic",
    )
    assert proc.returncode == 1
    assert "failed" in proc.stderr.splitlines()[-1] and "tau=-1" in proc.stderr.splitlines()[-1]
    frame = read(tmp_path, "fig10_11")
    assert sorted(frame["status"]) == ["failed", "ok", "ok"]
    bad = frame[frame["status"] == "failed"].iloc[0]
    assert "tau" in bad["error"] and bad["tau_s"] == -1


@pytest.mark.slow  # two CLI sweeps (10 s): make test-all runs it, make test stays near 2 min
def test_a_second_sweep_flies_nothing_and_writes_the_same_rows(tmp_path):
    first = sweep(tmp_path, "experiment=fig13", *TINY, sim="kinematic")
    rows1 = read(tmp_path, "fig13")
    second = sweep(tmp_path, "experiment=fig13", *TINY, sim="kinematic")
    rows2 = read(tmp_path, "fig13")
    assert first.returncode == second.returncode == EARLY
    assert second.stderr.count(": cached)") == 4 and first.stderr.count(": cached)") == 0
    pd.testing.assert_frame_equal(rows1, rows2)


@pytest.mark.slow  # the concurrent-sweeps test below also compares two flights of one table
def test_two_runs_of_the_same_config_give_identical_rows(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    for where in (a, b):
        assert sweep(where, "experiment=fig14_15", *TINY).returncode == EARLY
    ra, rb = read(a, "fig14_15"), read(b, "fig14_15")
    drop = ["run_dir"]
    pd.testing.assert_frame_equal(ra.drop(columns=drop), rb.drop(columns=drop))


@pytest.mark.slow  # submitit's local executor (10 s); make test sweeps on the joblib launcher
def test_sweep_through_submitit_local(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    proc = sweep(
        tmp_path,
        "experiment=fig13",
        "tau=2",
        "mission.max_steps=2",
        "scenario.count=2",
        "hydra/launcher=submitit_local",
        sim="kinematic",
    )
    assert proc.returncode == EARLY, proc.stderr[-2000:]
    frame = read(tmp_path, "fig13")
    assert len(frame) == 4 and set(frame["status"]) == {"ok"}  # 2 costs x 2 scenarios
    assert sorted(frame["scenario_index"]) == [0, 0, 1, 1]


# -- issue 9: a verified cache, safe concurrency, sweeps that finish, tidy ad-hoc tables ----

KINEMATIC = ["sim=kinematic", "mission.max_steps=2", "scenario.count=1"]
"""The 3-DOF, two steps, the paper's scenario only: a sweep that takes seconds."""


def adhoc(tmp_path, *args):
    return run_cli(["-m", *args, *KINEMATIC, f"results_dir={tmp_path / 'results'}"], tmp_path)


def entries(tmp_path):
    cache = RunCache(tmp_path / "results")
    keys = [p.name for p in cache.root.iterdir() if not p.name.startswith(".")]
    return cache, keys


@pytest.mark.parametrize(
    "damage, what",
    [
        (lambda e: os.truncate(e / "trajectory.csv", 1000), "trajectory.csv: 1000 bytes"),
        (lambda e: os.truncate(e / "summary.json", 100), "summary.json: 100 bytes"),
        (lambda e: (e / "mission.plan").unlink(), "mission.plan missing"),
        (lambda e: (e / "manifest.json").unlink(), "manifest.json missing"),
    ],
)
def test_a_damaged_cache_entry_does_not_verify(tmp_path, damage, what, caplog):
    cache = RunCache(tmp_path)
    with cache.lock("k"), cache.build("k") as entry:
        for name in (*RUN_FILES, "mission.plan"):  # an export too, as a sweep may keep
            (entry / name).write_text('{"steps": 2, "pad": "%s"}\n' % ("x" * 200))
        (entry / "trajectory.csv").write_text("t_s,x_m\n" + "0.1,2.0\n" * 500)
    assert cache.get("k") == {"steps": 2, "pad": "x" * 200}
    assert json.loads((cache.path("k") / "manifest.json").read_text())["trajectory_rows"] == 500
    damage(cache.path("k"))
    with caplog.at_level("WARNING"):
        assert cache.get("k") is None
    (line,) = [r.getMessage() for r in caplog.records]
    assert "k" in line and what in line and "flown again" in line


@pytest.mark.slow  # two CLI sweeps (10 s); make test checks each kind of damage on the cache
def test_a_truncated_trajectory_is_flown_again_and_reproduce_sees_it(tmp_path, monkeypatch):
    """Before: `make reproduce` said "up to date" and Fig. 10 showed 0.4 % coverage."""
    import reproduce

    job = ["experiment=fig10_11", "tau=6", *KINEMATIC]
    monkeypatch.setattr(
        reproduce, "sweep_jobs", lambda name, results: [[*job, f"results_dir={results}"]]
    )
    results = tmp_path / "results"
    assert sweep(tmp_path, *job[:2], *KINEMATIC[1:], sim="kinematic").returncode == EARLY
    assert reproduce.up_to_date("fig10_11", results) == 1
    (key,) = pd.read_csv(results / "fig10_11.csv")["run_key"]
    good = (results / "runs" / key / "trajectory.csv").read_bytes()
    os.truncate(results / "runs" / key / "trajectory.csv", 1000)
    assert reproduce.up_to_date("fig10_11", results) == 0
    again = sweep(tmp_path, *job[:2], *KINEMATIC[1:], sim="kinematic")
    logged = [ln for ln in (again.stdout + again.stderr).splitlines() if "verification" in ln]
    assert again.returncode == EARLY and len(logged) == 1
    assert key in logged[0] and "trajectory.csv: 1000 bytes" in logged[0]
    assert ": cached)" not in again.stderr
    assert (results / "runs" / key / "trajectory.csv").read_bytes() == good
    assert (results / "fig10_11_tau6_trajectory.csv").read_bytes() == good
    assert reproduce.up_to_date("fig10_11", results) == 1
    os.truncate(results / "fig10_11_tau6_trajectory.csv", 1000)  # the figure's copy
    assert reproduce.up_to_date("fig10_11", results) == 0


@pytest.mark.slow
def test_two_sweeps_at_once_on_one_results_folder_give_a_single_sweeps_table(tmp_path):
    """Before: both used the same multirun folder and .rows.jsonl; CSVs were corrupted and
    0-byte trajectories were cached for good. Here both share results_dir and sweep dir."""
    args = ["experiment=fig13", "tau=2,3", "mission.max_steps=2", "scenario.count=1"]
    cmd = [
        sys.executable,
        "-m",
        "uavcover.cli",
        "-m",
        *args,
        "sim=kinematic",
        f"results_dir={tmp_path / 'results'}",
        f"hydra.sweep.dir={tmp_path / 'multirun'}",
    ]
    procs = [
        subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        for _ in range(2)
    ]
    outs = [p.communicate(timeout=300) for p in procs]
    assert [p.returncode for p in procs] == [EARLY, EARLY], outs[0][1][-2000:]
    alone = tmp_path / "alone"
    alone.mkdir()
    assert sweep(alone, *args, sim="kinematic").returncode == EARLY
    drop = ["run_dir"]
    both, one = read(tmp_path, "fig13"), read(alone, "fig13")
    pd.testing.assert_frame_equal(both.drop(columns=drop), one.drop(columns=drop))
    cache, keys = entries(tmp_path)
    assert sorted(keys) == sorted(both["run_key"]) and all(cache.get(k) for k in keys)
    assert (tmp_path / "multirun-2" / "multirun.yaml").exists()  # the second one moved over


def test_a_second_reproduce_on_one_results_folder_exits_2_naming_the_first(tmp_path):
    from filelock import FileLock

    results = tmp_path / "results"
    results.mkdir()
    (results / ".reproduce.json").write_text('{"pid": 4242, "started": "today"}')
    with FileLock(str(results / ".reproduce.lock")):
        proc = subprocess.run(
            [sys.executable, str(REPO / "experiments" / "reproduce.py"), "--results", str(results)],
            capture_output=True,
            text=True,
            timeout=120,
        )
    assert proc.returncode == 2
    assert "another make reproduce is running" in proc.stderr and "pid 4242" in proc.stderr


def killing_sweep(tmp_path, kill: str, *args):
    """A fig10_11 sweep in ``tmp_path`` whose jobs with override ``kill`` kill their worker."""
    return run_cli(
        [
            "-m",
            "experiment=fig10_11",
            *args,
            f"results_dir={tmp_path / 'results'}",
            f"hydra.sweep.dir={tmp_path / 'multirun'}",
        ],
        tmp_path,
        UAVCOVER_TEST_KILL_JOB=kill,
    )


def test_a_killed_worker_becomes_a_failed_row_and_the_others_finish(tmp_path):
    """Before: joblib's TerminatedWorkerError aborted the sweep, no CSV, most jobs unrun."""
    proc = killing_sweep(tmp_path, "tau=3", "tau=2,3,4", *KINEMATIC)
    assert proc.returncode == 1, proc.stderr[-2000:]
    assert "runs again, alone" in proc.stderr
    frame = read(tmp_path, "fig10_11")
    assert sorted(frame[frame["status"] == "ok"]["tau_s"]) == [2.0, 4.0]
    bad = frame[frame["status"] == "failed"].iloc[0]
    assert "worker died twice" in bad["error"] and "SIGKILL" in bad["error"]
    assert bad["tau_s"] == 3 and bad["tau"] == 3 and bad["overrides"] == "tau=3"
    good = frame[frame["status"] == "ok"].iloc[0]
    for column in ("speed_m_s", "camera_radius_m", "turn_rates", "planner", "region", "sim"):
        assert bad[column] == good[column], column
    assert "tau=3" in proc.stderr.splitlines()[-1]


def test_batches_are_short_at_the_end_and_capped():
    from hydra_plugins.uavcover_sweeper import BATCHES_PER_WORKER, MAX_BATCH, batch_jobs

    assert batch_jobs(10, 2) == 1 and batch_jobs(0, 2) == 1  # a short launch: one job a task
    for jobs in (24, 108, 540, 1080, 10_000):
        for workers in (1, 2, 8):
            k = batch_jobs(jobs, workers)
            assert 1 <= k <= MAX_BATCH
            assert k == 1 or jobs / k >= BATCHES_PER_WORKER * workers


@pytest.mark.slow
def test_a_killed_worker_in_a_batch_costs_only_its_job(tmp_path):
    """24 jobs go to 2 workers in batches of 2: the job that kills its worker fails, its
    batch-mate and every other job fly."""
    taus = ",".join(str(t) for t in range(2, 26))
    proc = killing_sweep(
        tmp_path, "tau=5", f"tau={taus}", "sim=kinematic", "mission.max_steps=2", "scenario.count=1"
    )
    assert proc.returncode == 1, proc.stderr[-2000:]
    assert "batch_size=2" in proc.stdout + proc.stderr  # joblib's launch line
    frame = read(tmp_path, "fig10_11")
    assert len(frame) == 24
    (bad,) = frame[frame["status"] == "failed"].itertuples()
    assert bad.tau_s == 5.0 and "worker died twice" in bad.error
    assert (frame[frame["tau_s"] != 5.0]["status"] == "ok").all()


def test_an_unknown_option_in_one_job_stops_the_sweep_before_any_job_flies(tmp_path):
    """Before: `-m planner=rhc,zigzag` flew the first job, then aborted, dot-files left."""
    proc = sweep(tmp_path, "planner=rhc,zigzag", "mission.max_steps=2", sim="kinematic")
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines()[-1].startswith("uavcover: error: planner=zigzag")
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "results").exists() and not (tmp_path / "multirun").exists()


def test_a_failed_row_carries_the_config_columns_of_a_good_one(tmp_path):
    from conftest import compose_config

    from uavcover.cli import run_mission_from_config
    from uavcover.config import build_scenario
    from uavcover.sweep import config_columns

    cfg = compose_config(["experiment=fig13", "tau=3", *KINEMATIC])
    summary = run_mission_from_config(cfg, progress=False).summary()
    for scenario in (build_scenario(cfg), None):
        columns = config_columns(cfg, scenario)
        for key, value in columns.items():
            if value is not None or scenario is not None:
                assert (
                    summary[key] == pytest.approx(value)
                    if isinstance(value, float)
                    else (summary[key] == value)
                ), key


@pytest.mark.slow  # three CLI sweeps (14 s): make test-all runs it, make test stays near 2 min
def test_ad_hoc_sweeps_keep_their_own_tidy_tables(tmp_path):
    """Before: a second -m overwrote results/sweep.csv, no column named the swept key, and a
    radius x capacity sweep's summary was one cell, on Hydra's one-at-a-time launcher."""
    first = adhoc(tmp_path, "sensor.radius_m=40,50", "battery.capacity_mah=1000,2200")
    second = adhoc(tmp_path, "mission.entry.heading_deg=0,90")
    assert first.returncode == second.returncode == EARLY, first.stderr[-2000:]
    assert "Joblib.Parallel(n_jobs=-1" in first.stdout + first.stderr
    tables = sorted((tmp_path / "results").glob("sweep-*.csv"))
    assert len(tables) == 2
    a, b = (pd.read_csv(t) for t in tables)
    assert len(a) == 4 and len(b) == 2
    assert sorted(zip(a["sensor.radius_m"], a["battery.capacity_mah"], strict=True)) == [
        (40, 1000),
        (40, 2200),
        (50, 1000),
        (50, 2200),
    ]
    assert set(a["overrides"]) >= {"sensor.radius_m=40 battery.capacity_mah=1000"}
    assert a["experiment"].iloc[0] == tables[0].stem
    assert sorted(b["mission.entry.heading_deg"]) == [0, 90]
    summary = first.stderr[first.stderr.index("coverage [%]:") :]
    assert "battery.capacity_mah" in summary and "sensor.radius_m" in summary
    assert "40.0" in summary and "2200" in summary
    assert "ETA" in first.stderr


def test_a_long_mission_shows_a_progress_bar_on_a_terminal(monkeypatch, capsys):
    from uavcover import progress
    from uavcover.params import Scenario

    monkeypatch.setattr(progress, "_tty", lambda: True)
    bar = progress.mission_progress(Scenario(), delay_s=0.0)
    for t in (0.0, 100.0, 300.0):
        bar(t, Scenario().battery.usable_energy_j * (1 - t / 420))
    bar.close()
    err = capsys.readouterr().err
    assert "% of the budget" in err and "71%" in err
    monkeypatch.setattr(progress, "_tty", lambda: False)
    assert progress.mission_progress(Scenario()) is None


def test_the_report_is_up_to_date_only_while_its_inputs_are_unchanged(tmp_path):
    """A cached `make reproduce` skips the report whose first line stamps the digest of the
    result tables, the scripts and the package as they are now; any change redraws it."""
    import reproduce

    results, figures, report = tmp_path / "results", tmp_path / "figures", tmp_path / "r.md"
    results.mkdir()
    figures.mkdir()
    (results / "fig12.csv").write_text("a,b\n1,2\n")
    (figures / "table1.md").write_text("| x |\n")
    assert not reproduce.report_current(report, results, figures)  # none yet
    stamp = reproduce.REPORT_STAMP.format(reproduce.report_inputs_digest(results, figures))
    report.write_text(stamp + "\n# Results\n")
    assert reproduce.report_current(report, results, figures)
    (results / "fig12.csv").write_text("a,b\n1,3\n")  # a result changed
    assert not reproduce.report_current(report, results, figures)
    (results / "fig12.csv").write_text("a,b\n1,2\n")
    (figures / "table1.md").write_text("| y |\n")  # Table 1 redrawn differently
    assert not reproduce.report_current(report, results, figures)
    (figures / "table1.md").write_text("| x |\n")
    assert reproduce.report_current(report, results, figures)
    report.write_text("# Results\n")  # drawn by `make figures`: no stamp, so not known current
    assert not reproduce.report_current(report, results, figures)


def test_a_sweep_keeps_trajectory_csv_only_for_the_runs_it_exports(tmp_path):
    """A 6-DOF run's trajectory.csv is ~1 MB and cost an eighth of the run to write: a sweep
    keeps it for the runs it exports (here Fig. 10's example: tau = 6 s, scenario 0), or
    for every run with ``trajectory=true`` (other entries: the run key says which)."""
    args = ["experiment=fig10_11", "tau=5,6", "scenario.count=2"]
    proc = run_cli(["-m", *args, *KINEMATIC[:2], f"results_dir={tmp_path / 'results'}"], tmp_path)
    assert proc.returncode == EARLY, proc.stderr[-2000:]
    frame = read(tmp_path, "fig10_11")
    cache = RunCache(tmp_path / "results")
    kept = {
        (row.tau_s, row.scenario_index): "trajectory.csv" in cache.files(row.run_key)
        for row in frame.itertuples()
    }
    assert kept == {(5.0, 0): False, (5.0, 1): False, (6.0, 0): True, (6.0, 1): False}
    example = frame[(frame["tau_s"] == 6.0) & (frame["scenario_index"] == 0)].iloc[0]
    exported = tmp_path / "results" / "fig10_11_tau6_trajectory.csv"
    assert exported.read_bytes() == (cache.path(example.run_key) / "trajectory.csv").read_bytes()
    assert all(cache.get(k) is not None for k in frame["run_key"])  # entries without one verify
    proc = run_cli(
        ["-m", *args, *KINEMATIC[:2], "trajectory=true", f"results_dir={tmp_path / 'results'}"],
        tmp_path,
    )
    assert proc.returncode == EARLY, proc.stderr[-2000:]
    every = read(tmp_path, "fig10_11")
    assert all("trajectory.csv" in cache.files(k) for k in every["run_key"])
    # the others get entries of their own; the exported run kept its trajectory already
    assert set(every["run_key"]) & set(frame["run_key"]) == {example.run_key}
    cols = ["coverage_pct", "exit_distance_m", "energy_left_j"]
    assert every[cols].equals(frame[cols])  # the same missions


def test_trajectory_false_in_a_sweep_that_exports_is_refused_in_one_line(tmp_path):
    proc = run_cli(
        [
            "-m",
            "experiment=fig10_11",
            "tau=6",
            *KINEMATIC,
            "trajectory=false",
            f"results_dir={tmp_path / 'results'}",
        ],
        tmp_path,
    )
    assert proc.returncode == 2
    (line,) = proc.stderr.strip().splitlines()
    assert "trajectory=false" in line and "export_trajectory_tau_s=6" in line
    assert "allowed: null or true" in line and "Traceback" not in proc.stderr
    assert not (tmp_path / "results" / "fig10_11.csv").exists()


def test_the_index_written_from_a_sweeps_table_is_what_composing_every_job_gives(
    tmp_path, monkeypatch
):
    """After a sweep, make reproduce indexes the keys its table lists instead of composing
    every job again: they must be the keys composing every job finds."""
    import reproduce

    jobs = [["experiment=fig10_11", f"tau={t}", *KINEMATIC] for t in (5, 6)]
    monkeypatch.setattr(
        reproduce,
        "sweep_jobs",
        lambda name, results: [[*j, f"results_dir={results}"] for j in jobs],
    )
    results = tmp_path / "results"
    proc = sweep(tmp_path, "experiment=fig10_11", "tau=5,6", *KINEMATIC[1:], sim="kinematic")
    assert proc.returncode == EARLY, proc.stderr[-2000:]
    cache = RunCache(results)
    composed = reproduce.experiment_keys("fig10_11", results, cache)
    assert composed is not None and composed[2] and len(composed[0]) == 2  # composed, verified
    (results / "runs" / reproduce.KEY_INDEX / "fig10_11.json").unlink()
    reproduce.index_from_table("fig10_11", results)
    indexed = reproduce.experiment_keys("fig10_11", results, cache)
    assert indexed is not None and not indexed[2]  # from the index
    assert indexed[:2] == composed[:2]
    assert reproduce.up_to_date("fig10_11", results) == 2


def test_what_a_killed_worker_left_of_an_entry_goes_with_the_next_build(tmp_path):
    from uavcover.cache import STAGING

    cache = RunCache(tmp_path)
    staging = cache.root / STAGING
    for left in ("k-1-2", "other-1-2"):  # a killed build of k, one of another key
        (staging / left).mkdir(parents=True)
        (staging / left / "summary.json").write_text("{")
    with cache.lock("k"), cache.build("k") as entry:
        (entry / "summary.json").write_text('{"steps": 1}\n')
    assert cache.get("k") == {"steps": 1}
    assert sorted(p.name for p in staging.iterdir()) == ["other-1-2"]  # k's gone, not other's
    assert [p.name for p in cache.root.iterdir() if not p.name.startswith(".")] == ["k"]
