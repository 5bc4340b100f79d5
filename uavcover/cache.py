"""The run cache: ``<results_dir>/runs/<key>/``, each entry verified before it is trusted.

A run's key is a hash of everything that decides its outcome: the scenario (with the
fields the formulation ignores left out), the simulator settings, the code itself, the
versions of the numerical libraries it runs on and the arithmetic they use on this CPU
(``numeric_stack``: OpenBLAS's kernels and numpy's SIMD level, ``arithmetic.state``). The
missions are chaotic, so a last-digit difference changes a mission from the step it first
matters (with the same versions, forcing OpenBLAS's kernels moved the paper's mission at
tau = 6 s from 74.5 % to 63.3-72.5 %), and a cache filled under other arithmetic is flown
again rather than mixed in.

An entry is built in a temporary folder of the cache's own (``runs/.tmp/<key>-...``), its
``manifest.json`` written last (every file's name, size and sha256, and the row count of
``trajectory.csv`` where the run wrote one: a sweep's runs write it only where the sweep
exports them, ``cli.trajectory_wanted``), and the folder renamed into place whole. An
entry is used only if it verifies: the manifest parses and names this key, every file of
the manifest is there with its size and hash, ``trajectory.csv`` (if any) has its rows and
``summary.json`` parses. Anything
else (a truncated or deleted file, an entry from before manifests) is logged in one line
and the run is flown again. A lock per key (``runs/.locks/<key>.lock``, the ``filelock``
library) makes concurrent sweeps on one results folder fly a run once and never see a
half-replaced entry.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
import os
import shutil
import time
from collections.abc import Iterator
from contextlib import contextmanager
from functools import lru_cache
from pathlib import Path

from filelock import FileLock

from .params import Scenario

log = logging.getLogger(__name__)
PACKAGE_DIR = Path(__file__).resolve().parent
RUN_FILES = ("summary.json",)
"""Files every entry holds (trajectory.csv, the plots and the exports are kept too when a
sweep writes them: ``trajectory``, ``plot``, ``export.files``; the run key says whether
trajectory.csv is written)."""
STAGING = ".tmp"
"""Under ``runs/``: the folder entries are built in (``RunCache.build``). Its own, so that
looking for what a killed worker left of a key lists a handful of folders, not every entry
of the cache (22 ms a run in a cache of 19,000 entries)."""
MANIFEST = "manifest.json"
MANIFEST_FORMAT = 1


@lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """Hash of the package's source: a cached run is stale once the code changes."""
    h = hashlib.sha256()
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        h.update(path.relative_to(PACKAGE_DIR).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


NUMERIC_LIBRARIES = ("numpy", "scipy", "shapely", "numba", "llvmlite", "pandas", "pyproj")
"""The libraries whose versions key a run (``numeric_stack``): those the planners, the
geometry, the dynamics and the written files compute with."""


@lru_cache(maxsize=1)
def numeric_stack() -> dict[str, str]:
    """The versions a run's numbers follow from: Python, the ``NUMERIC_LIBRARIES`` and the
    GEOS library shapely is built on (it computes every area and distance), and the
    arithmetic the CPU gives them (``arithmetic.state``: OpenBLAS's kernels, numpy's SIMD)."""
    import platform
    from importlib.metadata import version

    import shapely

    from .arithmetic import state

    stack = {"python": platform.python_version(), "geos": shapely.geos_version_string}
    stack.update({name: version(name) for name in NUMERIC_LIBRARIES})
    stack["arithmetic"] = ", ".join(f"{k} {v}" for k, v in state().items())
    return stack


def run_key(scenario: Scenario, sim: dict) -> str:
    """Cache key of a run: the scenario, the simulator settings, the code version and the
    numerical libraries' (``numeric_stack``)."""
    s = dataclasses.asdict(scenario)
    st = s["settings"]
    rhc = st["rhc"]
    if rhc["turn_rates"] == "discrete":
        rhc["optimizer"] = rhc["xatol_rad_s"] = rhc["grid_points"] = None
        if st["planner"] == "rhc":  # the survey planners still turn at the range's bound
            st["range_bound_rad_s"] = None
    else:
        rhc["discrete_set_rad_s"] = None
    if st["constraint"] == "energy":
        st["duration_s"] = None
    sim = dict(sim)
    if sim.get("kind") == "kinematic":  # the 6-DOF's own settings do not matter then
        sim = {k: v for k, v in sim.items() if k in ("kind", "export")}
    text = json.dumps(
        {"scenario": s, "sim": sim, "code": code_fingerprint(), "stack": numeric_stack()},
        sort_keys=True,
        default=str,
    )
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def file_digest(path: Path) -> tuple[int, str, int]:
    """(size in bytes, sha256, number of newlines) of a file, read once."""
    h, size, lines = hashlib.sha256(), 0, 0
    with open(path, "rb") as f:
        while chunk := f.read(1 << 20):
            h.update(chunk)
            size += len(chunk)
            lines += chunk.count(b"\n")
    return size, h.hexdigest(), lines


def write_manifest(entry: Path, key: str) -> dict:
    """Describe every file of ``entry`` in its ``manifest.json`` (written last, atomically)."""
    files, rows = {}, None
    for path in sorted(p for p in entry.iterdir() if p.is_file() and p.name != MANIFEST):
        size, sha, lines = file_digest(path)
        files[path.name] = {"bytes": size, "sha256": sha}
        if path.name == "trajectory.csv":
            rows = lines - 1  # the header line
    manifest = {"format": MANIFEST_FORMAT, "key": key, "files": files, "trajectory_rows": rows}
    tmp = entry / f".{MANIFEST}.partial"
    tmp.write_text(json.dumps(manifest, indent=1, sort_keys=True) + "\n")
    tmp.replace(entry / MANIFEST)
    return manifest


def verify_entry(entry: Path, key: str) -> tuple[dict | None, str]:
    """``(summary, "")`` if ``entry`` verifies, else ``(None, what failed)``."""
    try:
        manifest = json.loads((entry / MANIFEST).read_text())
    except FileNotFoundError:
        return None, f"{MANIFEST} missing"
    except (OSError, ValueError) as ex:
        return None, f"{MANIFEST} unreadable ({type(ex).__name__})"
    if not isinstance(manifest, dict) or manifest.get("format") != MANIFEST_FORMAT:
        return None, f"{MANIFEST} of an unknown format"
    if manifest.get("key") != key:
        return None, f"{MANIFEST} names key {manifest.get('key')!r}"
    files = manifest.get("files") or {}
    missing = [n for n in RUN_FILES if n not in files]
    if missing:
        return None, f"{MANIFEST} lacks {', '.join(missing)}"
    for name, want in files.items():
        path = entry / name
        if not path.is_file():
            return None, f"{name} missing"
        if path.stat().st_size != want["bytes"]:
            return None, f"{name}: {path.stat().st_size} bytes, manifest says {want['bytes']}"
        size, sha, lines = file_digest(path)
        if sha != want["sha256"]:
            return None, f"{name}: sha256 differs from the manifest"
        if name == "trajectory.csv" and lines - 1 != manifest.get("trajectory_rows"):
            return None, (
                f"trajectory.csv: {lines - 1} rows, manifest says {manifest['trajectory_rows']}"
            )
    try:
        summary = json.loads((entry / "summary.json").read_text())
    except ValueError as ex:
        return None, f"summary.json does not parse ({ex})"
    if not isinstance(summary, dict):
        return None, "summary.json is not an object"
    return summary, ""


class RunCache:
    """Finished runs under ``<results_dir>/runs/<key>/``, written whole or not at all."""

    def __init__(self, results_dir: Path) -> None:
        self.root = Path(results_dir) / "runs"

    def path(self, key: str) -> Path:
        return self.root / key

    def lock(self, key: str) -> FileLock:
        """The lock of one key: hold it to read, fly and install that run."""
        locks = self.root / ".locks"
        locks.mkdir(parents=True, exist_ok=True)
        return FileLock(str(locks / f"{key}.lock"))

    def check(self, key: str) -> tuple[dict | None, str]:
        """``(summary, "")`` for a verified entry, ``(None, "")`` for none, else
        ``(None, what failed)``."""
        entry = self.path(key)
        if not entry.exists():
            return None, ""
        return verify_entry(entry, key)

    def get(self, key: str) -> dict | None:
        """The summary of a verified entry of ``key``, or None (a damaged one is logged)."""
        summary, problem = self.check(key)
        if problem:
            log.warning(
                "cache entry %s failed verification (%s); it will be flown again",
                self.path(key),
                problem,
            )
        return summary

    @contextmanager
    def build(self, key: str) -> Iterator[Path]:
        """A temporary folder for a new entry of ``key``; installed whole when the block
        ends without error (its manifest written last), discarded otherwise. Hold
        ``lock(key)`` around it."""
        staging = self.root / STAGING
        staging.mkdir(parents=True, exist_ok=True)
        for stale in staging.glob(f"{key}-*"):  # left by a killed worker
            shutil.rmtree(stale, ignore_errors=True)
        tmp = staging / f"{key}-{os.getpid()}-{time.time_ns()}"
        tmp.mkdir()
        try:
            yield tmp
            write_manifest(tmp, key)
            dest = self.path(key)
            if dest.exists():  # a damaged entry: move it aside, then install the new one
                trash = staging / f"{key}-old-{time.time_ns()}"
                dest.rename(trash)
                shutil.rmtree(trash, ignore_errors=True)
            tmp.rename(dest)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def files(self, key: str) -> list[str]:
        """The names of an entry's files (from its manifest)."""
        manifest = json.loads((self.path(key) / MANIFEST).read_text())
        return sorted(manifest["files"])

    def restore(self, key: str, run_dir: Path) -> None:
        """Copy an entry's files into a job's run directory."""
        run_dir.mkdir(parents=True, exist_ok=True)
        for name in self.files(key):
            shutil.copy2(self.path(key) / name, run_dir / name)

    def copy_out(self, key: str, name: str, dest: Path) -> None:
        """Copy one file of an entry to ``dest`` atomically (temp file, then rename)."""
        tmp = dest.with_name(f".{dest.name}.partial-{os.getpid()}")
        shutil.copy2(self.path(key) / name, tmp)
        tmp.replace(dest)
