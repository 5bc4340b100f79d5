"""Sweeps: one row per job, a tidy table per sweep, and the end-of-sweep summary.

Each sweep invocation keeps its state in its own folder, ``<hydra.sweep.dir>/.uavcover/``
(``sweep.json``: what is swept and where the table goes; ``started.jsonl``: which job
started in which process; ``rows.jsonl``: one row per finished job, appended under a lock),
so two sweeps never share a rows file and an interrupted sweep loses nothing. When the
sweep ends its rows become its table: ``<results_dir>/<experiment_name>.csv`` for a named
experiment (a re-run replaces its own table), ``<results_dir>/sweep-<start time>.csv`` for
an ad-hoc ``-m`` (never another sweep's), written under a lock per table. The runs
themselves are in the verified cache (:mod:`.cache`).
"""

from __future__ import annotations

import json
import logging
import math
import os
import time
from pathlib import Path
from typing import Any

import pandas as pd
from filelock import FileLock
from omegaconf import DictConfig, OmegaConf

from .cache import RUN_FILES, RunCache, code_fingerprint, run_key  # noqa: F401 (re-exported)

log = logging.getLogger(__name__)
CHOICE_COLUMNS = (
    "exit_reserve",
    "region",
    "planner",
    "turn_rates",
    "cost",
    "constraint",
    "power",
    "sim",
    "optimizer",
    "power_law",
)
NON_FIGURES = {"region_wkt", "no_fly_wkt", "labels", "wall_time_s"}
"""Summary keys kept out of the tables: the geometry (in the paths export when a figure needs
it), and the wall time, which differs on every run and would make a re-run rewrite them."""
SCENARIO_AXIS = "scenario.index"
"""The axis ``scenario.count`` sweeps: the summary gives the median over it."""
AD_HOC = "sweep"
"""``experiment_name`` of a sweep that names no experiment: its table is sweep-<time>.csv."""
STATE = ".uavcover"
INTERNAL = ("job", "cached")
"""Row fields kept in rows.jsonl but not in the table (the job number changes on a retry;
``cached`` is for the progress line: a cached sweep writes the same table)."""

LAST_SWEEP: dict[str, Any] = {}
"""What the last sweep in this process ended with (read by ``cli.main`` for its exit code)."""


def summary_row(summary: dict) -> dict:
    """The CSV columns of a summary: the choices, tau and every figure."""
    row = {k: summary.get(k) for k in CHOICE_COLUMNS}
    for k, v in summary.items():
        if k not in NON_FIGURES and k not in row:
            row[k] = v
    return row


def _wind_columns(c: dict) -> dict:
    """The wind settings of a raw config as the summary names them (``Wind.summary``)."""
    w = c.get("wind") or {"kind": "calm"}
    out = {"wind": w.get("kind")}
    if w.get("kind") != "calm":
        out.update(wind_speed_m_s=w.get("speed_m_s"), wind_from_deg=w.get("from_deg"))
    if w.get("kind") == "dryden":
        out.update(wind_intensity=w.get("intensity"), wind_seed=w.get("seed"))
    out["wind_aware"] = c["planner"].get("wind_aware")
    return out


def config_columns(cfg: DictConfig, scenario=None) -> dict:
    """The columns of a good row that come from the config (the formulation, region, tau,
    speed, camera radius, budgets, entry and exit), for a run that has no summary. From the
    validated scenario when it was built, else from the raw config."""
    from .regions import region_label

    if "hydra" in cfg:  # a composed sweep config: Hydra's node resolves only in a job
        cfg = OmegaConf.masked_copy(cfg, [k for k in cfg if k != "hydra"])
    c = OmegaConf.to_container(cfg, resolve=True)
    tr, con = c["turn_rates"], c["constraint"]
    try:
        region = region_label(str(c["region"]))
    except Exception:
        region = str(c["region"])
    row = {
        "region": region,
        "planner": c["planner"]["kind"],
        "turn_rates": tr["kind"],
        "cost": "decision" if c["cost"]["decision"] else "no_decision",
        "constraint": con["kind"],
        "power": c["power"]["mode"],
        "sim": c["sim"]["kind"],
        "optimizer": c["optimizer"],
        "exit_reserve": c["exit_reserve"],
        "power_law": c["power"]["law"],
        "omega_bound_rad_s": (
            tr.get("bound_rad_s")
            if tr["kind"] != "discrete"
            else max((abs(w) for w in tr["set_rad_s"]), default=None)
        ),
        "tau_s": c["tau"],
        "dt_s": c["dt_s"],
        "speed_m_s": c["vehicle"]["speed_m_s"],
        "camera_radius_m": c["sensor"]["radius_m"] if c["sensor"]["kind"] == "disk" else None,
        "duration_budget_s": con["duration_s"] if con["kind"] == "time" else None,
        "entry_x_m": c["mission"]["entry"]["x_m"],
        "entry_y_m": c["mission"]["entry"]["y_m"],
        "exit_x_m": c["mission"]["exit"]["x_m"],
        "exit_y_m": c["mission"]["exit"]["y_m"],
        **_wind_columns(c),
    }
    if scenario is not None:
        sc, st = scenario, scenario.settings
        row.update(
            region=sc.region_name,
            omega_bound_rad_s=(
                sc.omega_bound_rad_s
                if st.rhc.turn_rates == "range"
                else max(abs(w) for w in st.rhc.discrete_set_rad_s)
            ),
            omega_max_rad_s=sc.vehicle.omega_max_rad_s,
            energy_budget_j=sc.battery.usable_energy_j,
            entry_x_m=sc.entry.x_m,
            entry_y_m=sc.entry.y_m,
            exit_x_m=sc.exit_xy[0],
            exit_y_m=sc.exit_xy[1],
            origin_lon_deg=None if sc.origin_lonlat is None else sc.origin_lonlat[0],
            origin_lat_deg=None if sc.origin_lonlat is None else sc.origin_lonlat[1],
        )
    return row


def failed_row(cfg: DictConfig, error: BaseException | str, scenario=None) -> dict:
    """A row for a run that raised (or whose worker died): its config columns, the error."""
    text = error if isinstance(error, str) else f"{type(error).__name__}: {error}"
    try:
        columns = config_columns(cfg, scenario)
    except Exception:  # a config too broken to read: the error alone
        columns = {}
    return {"status": "failed", "error": text, **columns}


def override_key(text: str) -> str:
    """The key of an override string (``+a.b=1`` -> ``a.b``)."""
    return text.partition("=")[0].lstrip("+~").split("@")[0]


def job_columns(cfg: DictConfig, overrides: list[str], swept: list[str]) -> dict:
    """One column per swept key with its resolved value (a config group: the option chosen),
    and ``overrides``: the job's swept overrides as typed."""
    choices = cfg.hydra.runtime.choices if "hydra" in cfg else {}
    row: dict[str, Any] = {}
    for key in swept:
        if key in choices:
            value = choices[key]
        else:
            value = OmegaConf.select(cfg, key, default=None)
            if isinstance(value, DictConfig | list) or OmegaConf.is_config(value):
                value = json.dumps(OmegaConf.to_container(value, resolve=True))
        row[key] = value
    mine = [o for o in overrides if override_key(o) in swept]
    row["overrides"] = " ".join(mine)
    return row


class SweepState:
    """One sweep invocation's files in ``<sweep_dir>/.uavcover/``."""

    def __init__(self, sweep_dir: Path) -> None:
        self.dir = Path(sweep_dir) / STATE
        self.rows_path = self.dir / "rows.jsonl"
        self.started_path = self.dir / "started.jsonl"
        self.meta_path = self.dir / "sweep.json"
        self._meta: dict | None = None

    def lock(self) -> FileLock:
        self.dir.mkdir(parents=True, exist_ok=True)
        return FileLock(str(self.dir / "rows.lock"))

    def start(self, meta: dict) -> None:
        """Begin a sweep: forget an earlier sweep's rows in this folder, record ``meta``."""
        self.dir.mkdir(parents=True, exist_ok=True)
        for p in (self.rows_path, self.started_path):
            p.unlink(missing_ok=True)
        tmp = self.meta_path.with_suffix(".partial")
        tmp.write_text(json.dumps(meta, indent=1))
        tmp.replace(self.meta_path)
        self._meta = meta

    @property
    def meta(self) -> dict:
        """What the sweeper recorded at the start ({} outside uavcover's sweeper)."""
        if self._meta is None:
            try:
                self._meta = json.loads(self.meta_path.read_text())
            except (OSError, ValueError):
                self._meta = {}
        return self._meta

    def _append(self, path: Path, record: dict) -> None:
        line = json.dumps(record, default=_jsonable) + "\n"
        with self.lock():
            with open(path, "a+b") as f:  # appends go to the end whatever the seek
                end = f.seek(0, os.SEEK_END)
                if end:
                    f.seek(end - 1)
                    if f.read(1) != b"\n":  # a writer killed mid-line: keep that line apart
                        line = "\n" + line
                f.write(line.encode())

    def mark_started(self, num: int) -> None:
        self._append(self.started_path, {"job": num, "pid": os.getpid(), "t": time.time()})

    def append_row(self, row: dict) -> None:
        self._append(self.rows_path, row)

    def rows(self) -> list[dict]:
        return _read_lines(self.rows_path)

    def rows_since(self, offset: int) -> tuple[list[dict], int]:
        """The rows appended after byte ``offset`` (whole lines only: one being written waits
        for the next call) and the offset after them."""
        try:
            with open(self.rows_path, "rb") as f:
                f.seek(offset)
                data = f.read()
        except FileNotFoundError:
            return [], offset
        end = data.rfind(b"\n") + 1
        out = []
        for line in data[:end].splitlines():
            try:
                out.append(json.loads(line))
            except ValueError:  # not a row (never written whole)
                pass
        return out, offset + end

    def started(self) -> list[dict]:
        return _read_lines(self.started_path)


def _read_lines(path: Path) -> list[dict]:
    try:
        text = path.read_text()
    except FileNotFoundError:
        return []
    out = []
    for line in text.splitlines():
        try:
            out.append(json.loads(line))
        except ValueError:  # a line being written
            pass
    return out


def _jsonable(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return str(value)


def table_lock(results_dir: Path, name: str) -> FileLock:
    locks = Path(results_dir) / ".locks"
    locks.mkdir(parents=True, exist_ok=True)
    return FileLock(str(locks / f"{name}.csv.lock"))


def tidy(
    rows: list[dict], order: dict[int, int] | None = None, swept: list[str] = ()
) -> pd.DataFrame:
    """The sweep's table: one row per distinct run (a run two jobs share is one row), the
    jobs' config columns first, sorted by tau and the formulation (ties: sweep order)."""
    frame = pd.DataFrame(rows)
    if not len(frame):
        return frame
    order = order or {}
    if "job" in frame:
        frame["_order"] = [order.get(int(j), int(j)) if j == j else 1 << 30 for j in frame["job"]]
        frame = frame.sort_values("_order", kind="stable")
    ok = frame[frame["status"] == "ok"].drop_duplicates("run_key")
    bad = frame[frame["status"] != "ok"]
    if "_order" in bad:
        bad = bad.drop_duplicates("_order")
    keys = ["tau_s", *[c for c in CHOICE_COLUMNS if c in frame], "omega_bound_rad_s"]
    frame = (
        pd.concat([ok, bad])
        .sort_values([k for k in keys if k in frame], kind="stable", na_position="last")
        .drop(columns=[c for c in (*INTERNAL, "_order") if c in frame])
        .reset_index(drop=True)
    )
    first = ["experiment", "run_key", "status", "error", *CHOICE_COLUMNS, "omega_bound_rad_s"]
    first += ["tau_s"]
    swept = [c for c in swept if c in frame and c not in first]
    first = [c for c in first if c in frame] + swept + ["overrides"] * ("overrides" in frame)
    return frame[first + [c for c in frame.columns if c not in first]]


def table_name(results_dir: Path, experiment: str, started: float) -> str:
    """The table's stem: the experiment's name, or for an ad-hoc sweep ``sweep-<time>``
    (a free one: ``-2``, ``-3`` if another sweep started in the same second). Call under
    ``table_lock(results_dir, experiment)``."""
    if experiment != AD_HOC:
        return experiment
    stem = "sweep-" + time.strftime("%Y%m%d-%H%M%S", time.localtime(started))
    name, n = stem, 1
    while (Path(results_dir) / f"{name}.csv").exists():
        n += 1
        name = f"{stem}-{n}"
    return name


def write_table(results_dir: Path, name: str, frame: pd.DataFrame) -> Path:
    """Write ``<results_dir>/<name>.csv`` whole (temp file, then rename); an unchanged table
    keeps its file and time stamp. Call under the table's lock."""
    out = Path(results_dir) / f"{name}.csv"
    tmp = out.with_name(f".{out.name}.partial-{os.getpid()}")
    frame.to_csv(tmp, index=False, float_format="%.6g")
    if out.exists() and out.read_bytes() == tmp.read_bytes():
        tmp.unlink()
    else:
        tmp.replace(out)
    return out


def finish(
    state: SweepState,
    results_dir: Path,
    experiment: str,
    started: float,
    order: dict[int, int] | None = None,
    export_tau_s: float | None = None,
    export_paths: bool = False,
) -> tuple[pd.DataFrame, Path]:
    """Turn the sweep's rows into its table (and the figure's example run); returns both."""
    results_dir = Path(results_dir)
    results_dir.mkdir(parents=True, exist_ok=True)
    frame = tidy(state.rows(), order, list(state.meta.get("swept", [])))
    with table_lock(results_dir, experiment):  # ad-hoc sweeps share one: naming is a race
        name = table_name(results_dir, experiment, started)
        if experiment == AD_HOC and len(frame):
            frame["experiment"] = name
        out = write_table(results_dir, name, frame)
        if export_tau_s is not None and len(frame):
            export_trajectory(frame, results_dir, name, float(export_tau_s))
        if export_paths and len(frame):
            write_paths(frame, results_dir, name)
    return frame, out


def export_trajectory(frame: pd.DataFrame, results_dir: Path, experiment: str, tau: float):
    """Copy the run at ``tau`` of the paper's scenario (the figure's example mission, scenario
    0) out of the cache, from a verified entry only, next to the experiment's table."""
    ok = frame[(frame["status"] == "ok") & ((frame["tau_s"] - tau).abs() < 1e-9)]
    if "scenario_index" in ok:
        ok = ok[ok["scenario_index"] == 0]
    if ok.empty:
        return
    key = str(ok.iloc[0]["run_key"])
    cache = RunCache(results_dir)
    stem = f"{experiment}_tau{tau:g}"
    with cache.lock(key):
        if cache.get(key) is None:
            log.warning("not exporting %s: its cache entry %s does not verify", stem, key)
            return
        if "trajectory.csv" not in cache.files(key):
            log.warning("not exporting %s: run %s wrote no trajectory.csv", stem, key)
            return
        cache.copy_out(key, "trajectory.csv", results_dir / f"{stem}_trajectory.csv")
        out = results_dir / f"{stem}_summary.json"
        tmp = out.with_name(f".{out.name}.partial")
        tmp.write_text(committed_summary(cache.path(key) / "summary.json"))
        tmp.replace(out)


def committed_summary(path: Path) -> str:
    """A run's summary.json as results/ keeps it: without ``wall_time_s``, which differs on
    every run (so a re-run leaves the committed copy byte for byte)."""
    summary = json.loads(Path(path).read_text())
    summary.pop("wall_time_s", None)
    return json.dumps(summary, indent=2) + "\n"


PATHS_TOLERANCE_M = 0.1
"""Douglas-Peucker tolerance of the flown paths in ``<experiment>_paths.json`` [m]: the
drawn path and the area recomputed from it are then within 0.1 m of the flown ones."""


def paths_document(frame: pd.DataFrame, results_dir: Path) -> dict:
    """Each ok run's flown path (thinned, in cm) and its region and no-fly zones, from its
    verified cache entry: what a figure that draws the paths needs, in a committed file."""
    import shapely

    cache = RunCache(results_dir)
    runs = {}
    for key in frame.loc[frame["status"] == "ok", "run_key"].astype(str):
        summary = cache.get(key)
        if summary is None:
            raise ValueError(f"cache entry {key} does not verify; cannot export its path")
        if "trajectory.csv" not in cache.files(key):
            raise ValueError(f"run {key} wrote no trajectory.csv; cannot export its path")
        traj = pd.read_csv(cache.path(key) / "trajectory.csv", usecols=["x_m", "y_m"])
        line = shapely.LineString(traj[["x_m", "y_m"]].to_numpy())
        xy = shapely.get_coordinates(line.simplify(PATHS_TOLERANCE_M, preserve_topology=False))
        runs[key] = {
            "x_m": [round(float(v), 2) for v in xy[:, 0]],
            "y_m": [round(float(v), 2) for v in xy[:, 1]],
            **{k: summary.get(k) for k in ("region_wkt", "no_fly_wkt", "camera_radius_m")},
        }
    return {"tolerance_m": PATHS_TOLERANCE_M, "runs": runs}


def paths_file(results_dir: Path, experiment: str) -> Path:
    return Path(results_dir) / f"{experiment}_paths.json"


def write_paths(frame: pd.DataFrame, results_dir: Path, experiment: str) -> Path:
    """Write ``<experiment>_paths.json`` whole (temporary file, then rename)."""
    out = paths_file(results_dir, experiment)
    tmp = out.with_name(f".{out.name}.partial")
    tmp.write_text(json.dumps(paths_document(frame, results_dir), sort_keys=True) + "\n")
    tmp.replace(out)
    return out


def paths_are_current(frame: pd.DataFrame, results_dir: Path, experiment: str) -> bool:
    """True if ``<experiment>_paths.json`` is what :func:`write_paths` would write now."""
    path = paths_file(results_dir, experiment)
    try:
        return json.loads(path.read_text()) == paths_document(frame, results_dir)
    except (OSError, ValueError):
        return False


def export_is_current(results_dir: Path, experiment: str, tau: float, key: str) -> bool:
    """True if the exported copies of run ``key`` match its (verified) cache entry."""
    from .cache import file_digest

    cache = RunCache(results_dir)
    if cache.get(key) is None:
        return False
    manifest = json.loads((cache.path(key) / "manifest.json").read_text())
    stem = f"{experiment}_tau{tau:g}"
    copy = Path(results_dir) / f"{stem}_trajectory.csv"
    want = manifest["files"].get("trajectory.csv")
    if want is None or not copy.is_file() or file_digest(copy)[1] != want["sha256"]:
        return False
    copy = Path(results_dir) / f"{stem}_summary.json"
    try:
        return copy.read_text() == committed_summary(cache.path(key) / "summary.json")
    except OSError:
        return False


def _labels(column: pd.Series) -> pd.Series:
    """A column's values as short labels (floats to 4 places, a missing value as null)."""
    values = column.round(4) if column.dtype.kind == "f" else column
    return values.map(
        lambda v: "null" if pd.isna(v) else f"{v:g}" if isinstance(v, float) else str(v)
    )


def summary_table(frame: pd.DataFrame, experiment: str, axes: list[str] | None = None) -> str:
    """One screen: coverage % and exit distance over the axes actually swept (the first, tau
    if swept, down; the others across), then every failure with its overrides."""
    if frame.empty:
        return f"[{experiment}] no runs"
    ok = frame[frame["status"] == "ok"].copy()
    lines = [f"[{experiment}] {len(ok)} ok, {len(frame) - len(ok)} failed"]
    axes = [a for a in (axes or []) if a in ok and ok[a].nunique(dropna=False) > 1]
    aggregate = "first"
    if SCENARIO_AXIS in axes:  # one column per scenario would not fit: their median
        axes.remove(SCENARIO_AXIS)
        aggregate = "median"
        lines.append(f"(median over {ok[SCENARIO_AXIS].nunique()} scenarios per cell)")
    if not ok.empty:
        if not axes:  # nothing varies: fall back to the formulation columns
            axes = [
                c
                for c in ("tau_s", *CHOICE_COLUMNS, "omega_bound_rad_s")
                if c in ok and ok[c].nunique(dropna=False) > 1
            ]
        if "tau" in axes:
            axes.remove("tau")
            axes.insert(0, "tau")
        down = axes[0] if axes else "tau_s"
        across = axes[1:]
        if ok[down].isna().any():  # e.g. turn_rates.bound_rad_s=0.3142,null
            ok[down] = _labels(ok[down])
        labels = ok[across].apply(_labels)
        ok["series"] = labels.agg(" ".join, axis=1) if across else experiment
        for value, name in (
            ("coverage_pct", "coverage [%]"),
            ("exit_distance_m", "exit distance [m]"),
        ):
            table = ok.pivot_table(index=down, columns="series", values=value, aggfunc=aggregate)
            table.columns.name = " ".join(across) if across else None
            lines += [f"{name}:", table.round(1).to_string()]
    for _, r in frame[frame["status"] != "ok"].iterrows():
        where = r.get("overrides") or f"tau={r.get('tau_s')}"
        lines.append(f"FAILED {where}: {r.get('error')}")
    return "\n".join(lines)
