"""`make reproduce`: every sweep of the paper's Section 5, then the figures and the report.

Runs ``uavcover -m experiment=<name>`` for each experiment (Hydra's joblib launcher, both
cores), then ``figures/make_all.py`` and ``experiments/report.py``. A failed run does not
stop the others; the command exits non-zero at the end and names every failed run.

An experiment is skipped as up to date only if every run it would fly is in the cache and
verifies (manifest, sizes, hashes, rows), its table lists exactly those runs, all ok, and
the figure's exported example run matches its cache entry; a damaged entry is re-flown.
The figures and the report are redrawn only when what they are drawn from changed (a digest
of it in ``figures/inputs.sha256`` and in the report's first line).
One ``make reproduce`` at a time per results folder: a second one exits 2 at once, naming
the one that runs (it would only redo the first's work, and a silent wait looks like a
hang); concurrent sweeps on one folder are safe anyway (locks per run and per table).
"""

from __future__ import annotations

import argparse
import hashlib
import itertools
import json
import os
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
EXPERIMENTS = (
    "fig10_11",
    "fig12",
    "fig13",
    "fig14_15",
    "baselines",
    "fields",
    "exit_reserve",
    "airframe_power",
)
FIGURES = ("fig10", "fig11", "fig12", "fig13", "fig14", "fig15", "baselines", "fields")


def run(cmd: list[str]) -> int:
    print("+", " ".join(cmd), flush=True)
    return subprocess.call(cmd, cwd=REPO)


def sweep_jobs(name: str, results: Path) -> list[list[str]]:
    """The overrides of every job of an experiment's sweep, as Hydra's basic sweeper makes them."""
    from hydra import compose
    from hydra.core.override_parser.overrides_parser import OverridesParser

    cfg = compose("config", overrides=[f"experiment={name}"], return_hydra_config=True)
    parser = OverridesParser.create()
    axes = []
    for key, value in (cfg.hydra.sweeper.params or {}).items():
        (override,) = parser.parse_overrides([f"{key}={'null' if value is None else value}"])
        values = (
            list(override.sweep_string_iterator()) if override.is_sweep_override() else [str(value)]
        )
        axes.append([f"{key}={v}" for v in values])
    count = int(cfg.scenario.count)
    if count > 1 and "scenario.index" not in (cfg.hydra.sweeper.params or {}):
        axes.append([f"scenario.index={k}" for k in range(count)])  # as the sweeper adds it
    return [
        [f"experiment={name}", f"results_dir={results}", *combo]
        for combo in itertools.product(*axes)
    ]


def job_config(overrides: list[str], _memo: dict = {}):  # noqa: B006 (a per-process memo)
    """One job's composed config, for checking a cached sweep cheaply: Hydra composes each
    distinct set of config-group choices once, each distinct override is parsed once, and a
    job's plain values are then set on that composition (as Hydra's compose ends with).

    The config returned is shared: the next call with the same groups and keys overwrites
    its values (every job of a sweep sets the same keys), so use it before the next call."""
    from hydra import compose
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from omegaconf import OmegaConf

    from uavcover.cli import CONF_DIR

    parsed = []
    for text in overrides:
        if text not in _memo:
            parser = _memo.setdefault("", OverridesParser.create())  # "" is no override
            (o,) = parser.parse_overrides([text])
            _memo[text] = (o, (Path(CONF_DIR) / o.key_or_group).is_dir())
        parsed.append(_memo[text])
    groups = tuple(o.input_line for o, group in parsed if group)
    values = [o for o, group in parsed if not group]
    if any(o.is_add() or o.is_delete() or o.is_sweep_override() for o in values):
        return compose("config", overrides=overrides)
    base = (groups, tuple(o.key_or_group for o in values))
    if base not in _memo:
        _memo[base] = compose("config", overrides=list(groups))
    cfg = _memo[base]
    try:
        for o in values:  # the schema still checks each key and type
            OmegaConf.update(cfg, o.key_or_group, o.value(), merge=False)
    except Exception:  # anything unusual: let Hydra compose it whole
        del _memo[base]  # it may be half updated
        return compose("config", overrides=overrides)
    return cfg


KEY_INDEX = ".keys"
"""Under ``<results>/runs/``: each experiment's run keys, with the digest of what they were
computed from (``key_inputs_digest``), so that a cached reproduce need not compose every
job's config and scenario again to know which entries to verify."""


def key_inputs_digest(name: str, results: Path) -> str:
    """sha256 over everything an experiment's run keys follow from: its name and results
    folder, the package's code fingerprint, the numerical libraries' versions, Hydra's and
    OmegaConf's, and every file of ``conf/``, ``hydra_plugins/`` and ``examples/`` (the
    configs, the sweeper that adds the scenario axis, the region files the configs name)."""
    import hydra
    import omegaconf

    from uavcover.cache import code_fingerprint, numeric_stack

    h = hashlib.sha256()
    stack = [f"{lib}={version}" for lib, version in sorted(numeric_stack().items())]
    versions = (hydra.__version__, omegaconf.__version__, *stack)
    for part in (name, str(results.resolve()), code_fingerprint(), *versions):
        h.update(part.encode() + b"\0")
    for root in ("conf", "hydra_plugins", "examples"):
        for path in sorted((REPO / root).rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts:
                rel = path.relative_to(REPO).as_posix().encode()
                h.update(rel + b"\0" + hashlib.sha256(path.read_bytes()).digest())
    return h.hexdigest()


def entry_verifies(name: str, cache, key: str) -> bool:
    """Whether ``key``'s cache entry is there and verifies (printing why for a damaged one)."""
    summary, problem = cache.check(key)
    if summary is None and problem:
        print(f"[{name}] cache entry {key} is damaged ({problem}): re-flying")
    return summary is not None


def export_choices(cfg) -> dict:
    """What an experiment's config exports: ``export``, the tau of its example run (or None),
    and ``paths``, whether it exports every run's path."""
    tau = cfg.get("export_trajectory_tau_s")
    return {"export": None if tau is None else float(tau), "paths": bool(cfg.get("export_paths"))}


def experiment_keys(name: str, results: Path, cache) -> tuple[list[str], dict, bool] | None:
    """Every job's run key in sweep order, what the figure exports (``export``: the tau of
    its example run or None, ``paths``: whether it exports paths), and whether every entry
    was verified on the way: from the key index when its digest matches (not verified),
    else by composing every job and verifying its entry (then indexed). None, printing why
    for a damaged one, as soon as an entry is missing or damaged while composing (a sweep
    must fly anyway; the index then waits for it)."""
    from hydra import initialize_config_dir

    from uavcover.cli import CONF_DIR, export_settings
    from uavcover.config import build_scenario, register_configs, sim_settings
    from uavcover.sweep import run_key

    digest = key_inputs_digest(name, results)
    index = results / "runs" / KEY_INDEX / f"{name}.json"
    try:
        memo = json.loads(index.read_text())
        if memo.get("inputs") == digest:
            return list(memo["keys"]), dict(memo["exports"]), False
    except (OSError, ValueError, KeyError, TypeError):
        pass
    register_configs()
    keys: list[str] = []
    exports = {"export": None, "paths": False}
    with initialize_config_dir(config_dir=CONF_DIR, version_base=None):
        for overrides in sweep_jobs(name, results):
            cfg = job_config(overrides)
            key = run_key(
                build_scenario(cfg),
                {**sim_settings(cfg), "export": export_settings(cfg, sweep=True)},
            )
            if not entry_verifies(name, cache, key):
                return None
            keys.append(key)
            exports = export_choices(cfg)
    write_index(name, results, keys, exports, digest)
    return keys, exports, True


def up_to_date(name: str, results: Path) -> int:
    """The number of runs if ``results/<name>.csv`` holds exactly what the code and configs
    would fly now (every job's cache entry present and verified, every row ok, the exported
    example run a copy of its entry), else 0 (printing why, for a damaged entry)."""
    from uavcover.sweep import RunCache, export_is_current, paths_are_current

    csv = results / f"{name}.csv"
    if not csv.exists():
        return 0
    import pandas as pd  # here, not above: uavcover must load numpy first (``arithmetic``)

    rows = pd.read_csv(csv)
    if rows.empty or (rows["status"] != "ok").any():
        return 0
    cache = RunCache(results)
    found = experiment_keys(name, results, cache)
    if found is None:
        return 0
    keys, exports, verified = set(found[0]), found[1], found[2]
    if not verified and not all(entry_verifies(name, cache, k) for k in sorted(keys)):
        return 0  # keys from the index: every entry verified here
    export, paths = exports["export"], exports["paths"]
    if keys != set(rows["run_key"]):
        return 0
    if paths and not paths_are_current(rows, results, name):
        print(f"[{name}] results/{name}_paths.json differs from the cache: re-writing")
        return 0
    if export is not None:
        tau = float(export)
        at = rows[(rows["tau_s"] - tau).abs() < 1e-9]
        if "scenario_index" in at:  # the figure's example is the paper's scenario, 0
            at = at[at["scenario_index"] == 0]
        if at.empty or not export_is_current(results, name, tau, str(at.iloc[0]["run_key"])):
            print(f"[{name}] the exported tau = {tau:g} s run differs from its cache entry")
            return 0
    return len(keys)


def single_instance(results: Path):
    """Hold ``<results>/.reproduce.lock`` for this run, or None if another run holds it."""
    from filelock import FileLock, Timeout

    results.mkdir(parents=True, exist_ok=True)
    lock = FileLock(str(results / ".reproduce.lock"))
    try:
        lock.acquire(timeout=0)
    except Timeout:
        return None
    info = {"pid": os.getpid(), "started": time.strftime("%Y-%m-%d %H:%M:%S")}
    (results / ".reproduce.json").write_text(json.dumps(info))
    return lock


def holder(results: Path) -> str:
    try:
        info = json.loads((results / ".reproduce.json").read_text())
        return f"pid {info['pid']}, started {info['started']}"
    except (OSError, ValueError, KeyError):
        return "pid unknown"


FIGURE_STAMP = "inputs.sha256"
"""In the figures folder: the digest of everything the figures were last drawn from."""


def figure_inputs_digest(results: Path) -> str:
    """sha256 over what the figures are drawn from: the result tables (``results/*.csv``,
    ``*.json``), the figure scripts and the package they import, each by name and content."""
    tables = sorted(
        p
        for p in [*results.glob("*.csv"), *results.glob("*.json")]
        if not p.name.startswith(".")  # .reproduce.json: the running reproduce's pid
    )
    files = [(f"results/{p.name}", p) for p in tables]
    code = sorted([*(REPO / "figures").glob("*.py"), *(REPO / "uavcover").rglob("*.py")])
    files += [(p.relative_to(REPO).as_posix(), p) for p in code]
    h = hashlib.sha256()
    for name, path in files:
        h.update(name.encode() + b"\0" + hashlib.sha256(path.read_bytes()).digest())
    return h.hexdigest()


REPORT_STAMP = "<!-- drawn from inputs sha256 {} -->"
"""The report's first line: the digest of what it was drawn from (``report_inputs_digest``)."""


def report_inputs_digest(results: Path, figures: Path) -> str:
    """sha256 over what the report is drawn from: the figures' inputs (the result tables, the
    figure scripts it imports, the package), its own scripts and ``figures/table1.md``."""
    h = hashlib.sha256(figure_inputs_digest(results).encode())
    for path in (REPO / "experiments" / "report.py", REPO / "experiments" / "claims.py"):
        h.update(path.name.encode() + b"\0" + hashlib.sha256(path.read_bytes()).digest())
    table1 = figures / "table1.md"
    h.update(b"table1.md\0" + (table1.read_bytes() if table1.exists() else b"(missing)"))
    return h.hexdigest()


def report_current(report: Path, results: Path, figures: Path) -> bool:
    """True if ``report`` starts with the stamp of the inputs as they are now."""
    if not report.exists():
        return False
    with report.open() as f:
        first = f.readline().strip()
    return first == REPORT_STAMP.format(report_inputs_digest(results, figures))


def figures_current(figures: Path, results: Path) -> bool:
    """True if every figure exists and ``FIGURE_STAMP`` holds the digest of the inputs as
    they are now (by content: a fresh clone's file times say nothing)."""
    if not all((figures / f"{n}.png").exists() for n in FIGURES):
        return False
    stamp = figures / FIGURE_STAMP
    return stamp.exists() and stamp.read_text().strip() == figure_inputs_digest(results)


def checked_experiments(names: list[str], results: Path) -> dict[str, int]:
    """``up_to_date`` of every experiment, on both cores (each check composes every job's
    config and verifies its cache entry)."""
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    if len(names) < 2:
        return {n: up_to_date(n, results) for n in names}
    with ProcessPoolExecutor(2, mp_context=get_context("spawn")) as pool:
        return dict(zip(names, pool.map(up_to_date, names, [results] * len(names)), strict=True))


def index_from_table(name: str, results: Path) -> None:
    """Index the run keys of the table a sweep of ``name`` just wrote (``KEY_INDEX``): the
    keys the sweep computed from Hydra's own composition of each job, so that the check
    after the sweeps (``up_to_date``) verifies their entries without composing every job's
    config and scenario again (~7 s over every experiment). A table with a failed row is
    not indexed."""
    import pandas as pd
    from hydra import compose, initialize_config_dir

    from uavcover.cli import CONF_DIR
    from uavcover.config import register_configs

    try:
        rows = pd.read_csv(results / f"{name}.csv")
    except (OSError, ValueError):
        return
    if rows.empty or (rows["status"] != "ok").any():
        return
    register_configs()
    with initialize_config_dir(config_dir=CONF_DIR, version_base=None):
        cfg = compose("config", overrides=[f"experiment={name}"])
    write_index(name, results, [str(k) for k in rows["run_key"]], export_choices(cfg))


def write_index(
    name: str, results: Path, keys: list[str], exports: dict, digest: str | None = None
) -> None:
    """``results/runs/.keys/<name>.json``: the run keys and exports with their inputs'
    digest (``digest``, when the caller has it: ``key_inputs_digest`` reads every file of
    ``conf/``, ``hydra_plugins/`` and ``examples/``)."""
    index = results / "runs" / KEY_INDEX / f"{name}.json"
    index.parent.mkdir(parents=True, exist_ok=True)
    digest = digest or key_inputs_digest(name, results)
    tmp = index.with_name(f".{index.name}.{os.getpid()}")
    tmp.write_text(json.dumps({"inputs": digest, "keys": keys, "exports": exports}))
    tmp.replace(index)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiments", nargs="*", default=list(EXPERIMENTS))
    parser.add_argument(
        "--results",
        type=Path,
        default=REPO / "results",
        help="results folder (CSVs and the run cache)",
    )
    parser.add_argument(
        "--figures", type=Path, default=REPO / "figures", help="where the figures go"
    )
    parser.add_argument("--report", type=Path, default=REPO / "docs" / "results.md")
    parser.add_argument("overrides", nargs="*", help="extra Hydra overrides for every sweep")
    args = parser.parse_args(argv)
    lock = single_instance(args.results)
    if lock is None:
        print(
            f"reproduce: another make reproduce is running on {args.results} "
            f"({holder(args.results)}); wait for it to finish, or use --results elsewhere",
            file=sys.stderr,
        )
        return 2
    try:
        return _reproduce(args)
    finally:
        lock.release()


def _reproduce(args) -> int:
    started = time.perf_counter()
    uavcover = str(Path(sys.executable).with_name("uavcover"))
    failed: list[str] = []
    flew = False
    checked = {} if args.overrides else checked_experiments(args.experiments, args.results)
    swept: list[str] = []
    unfinished: set[str] = set()  # sweeps that failed (already named in ``failed``)
    for name in args.experiments:
        runs = checked.get(name, 0)
        if runs:
            print(
                f"[{name}] up to date: {runs} runs, every one in the cache under the current "
                "code and configs (nothing to fly)",
                flush=True,
            )
            continue
        flew = True
        swept.append(name)
        sweep = [
            uavcover,
            "-m",
            f"experiment={name}",
            f"results_dir={args.results}",
            f"hydra.sweep.dir={args.results.parent / 'multirun' / name}",
            *args.overrides,
        ]
        status = run(sweep)
        if status == 3:  # every run flew; some ended early or entered a no-fly zone (warned)
            continue
        if status != 0:
            unfinished.add(name)
            csv = args.results / f"{name}.csv"
            import pandas as pd

            rows = pd.read_csv(csv) if csv.exists() else pd.DataFrame()
            bad = rows[rows["status"] != "ok"] if len(rows) else rows
            failed += [f"{name} {r.overrides}: {r.error}" for r in bad.itertuples()] or [
                f"{name}: the sweep did not finish"
            ]
    if swept and not args.overrides:  # check what flew, and index its run keys (KEY_INDEX)
        for name in swept:
            if name not in unfinished:
                index_from_table(name, args.results)
        for name, runs in checked_experiments(swept, args.results).items():
            if not runs and name not in unfinished:
                failed.append(f"{name}: its table does not match the cache after the sweep")
    args.figures.mkdir(parents=True, exist_ok=True)
    if flew or not figures_current(args.figures, args.results):
        cmd = [
            sys.executable,
            "figures/make_all.py",
            "--results",
            str(args.results),
            "--out",
            str(args.figures),
        ]
        if run(cmd) != 0:
            failed.append(" ".join(cmd[1:]) + " failed")
        else:  # drawn from these inputs
            (args.figures / FIGURE_STAMP).write_text(figure_inputs_digest(args.results) + "\n")
    else:
        print("figures: up to date (drawn from the results and scripts as they are)", flush=True)
    if report_current(args.report, args.results, args.figures):
        print("report: up to date (drawn from the results and scripts as they are)", flush=True)
    else:
        stamp = REPORT_STAMP.format(report_inputs_digest(args.results, args.figures))
        cmd = [
            sys.executable,
            "experiments/report.py",
            "--results",
            str(args.results),
            "--out",
            str(args.report),
            "--figures",
            str(args.figures),
            "--first-line",
            stamp,
        ]
        if run(cmd) != 0:
            failed.append(" ".join(cmd[1:]) + " failed")
    print(f"reproduce: {time.perf_counter() - started:.1f} s wall", flush=True)
    if failed:
        print("reproduce: FAILED:\n  " + "\n  ".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
