"""The ``uavcover`` command: a thin Hydra app over ``conf/`` around ``run_mission``.

Bad input (an unknown option, a value out of range, a bad region) ends with one line on
stderr naming the field and what is allowed, exit status 2, and no result files.

``--help`` is conf/hydra/help/uavcover.yaml: a description, the config groups, examples and
every key with its value, unit and meaning; ``--cfg job`` (and ``--cfg all``) print Hydra's
YAML with each key's unit and meaning as a trailing comment. Both come from the docstrings
of the structured config (:mod:`.keyhelp`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import json
import logging
import os
import shutil
import sys
import tempfile
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.errors import ConfigCompositionException, MissingConfigException, OverrideParseException
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from .config import (
    CONF_DIR,
    ExportConf,
    SimConf,
    build_scenario,
    register_configs,
    sim_settings,
    unread_planner_keys,
)
from .params import ParameterError
from .result import NORMAL_ENDS, MissionResult, write_csv

log = logging.getLogger("uavcover")
EXIT_BAD_INPUT = 2
EXIT_ABNORMAL_END = 3
"""A mission that ended other than at the exit or with its budget spent (``max_steps``, or
``stall`` on the 6-DOF), or whose flown path entered a no-fly zone: its files are written, a
warning says why, and the exit status is 3."""
SWEEP_NAMED = 5
"""Runs a sweep's no-fly warning names (the table has the rest): a gusty wind sweep can have
dozens, and the warning stays one readable line."""
OUTPUT_FILES = (
    "trajectory.csv",
    "summary.json",
    "mission.png",
    "tracking.png",
    "mission.geojson",
    "mission.plan",
    "mission.waypoints",
    "mission.kml",
)


def make_executor(scenario, sim: dict):
    """The executor for ``sim=kinematic`` (None: the planner's own) or ``sim=sixdof``.

    The 6-DOF flies the 1/10 Navion resized to ``scenario.vehicle``; a vehicle it cannot fly
    raises ``ParameterError`` naming the key and the range that works (:mod:`.flyable`).
    """
    if sim["kind"] == "sixdof":
        from .flyable import build_aircraft

        return build_aircraft(
            scenario.vehicle,
            altitude_m=float(sim["altitude_m"]),
            tau_s=scenario.step_s,  # the planner's step (tau, or a survey's guidance_s)
            dt_int_s=float(sim["dt_int_s"]),
        )
    return None


def fly(scenario, sim: dict, progress=None, coverage_samples: bool = True) -> MissionResult:
    """Fly a validated scenario on the ``sim`` group's executor, labelled for the outputs
    (``progress``: ``run_mission``'s per-step hook, e.g. ``progress.mission_progress``;
    ``coverage_samples``: the per-sample covered area, for trajectory.csv)."""
    from .airspace import build_region
    from .mission import run_mission

    build_region(scenario)  # fail on a bad region before any flying
    executor = make_executor(scenario, sim)
    result = run_mission(scenario, executor, progress=progress, coverage_samples=coverage_samples)
    result.labels.update(sim=sim["kind"], region=scenario.region_name)
    return result


def run_mission_from_config(cfg: DictConfig, progress: bool = True) -> MissionResult:
    """Validate the config and fly its mission (no files written); on a terminal, a
    mission that runs longer than a few seconds shows a progress bar on stderr."""
    from .progress import mission_progress

    scenario = build_scenario(cfg)
    sim = sim_settings(cfg)
    bar = mission_progress(scenario) if progress else None
    try:
        return fly(scenario, sim, progress=bar)
    finally:
        if bar is not None:
            bar.close()


def export_settings(cfg: DictConfig, sweep: bool = False) -> dict:
    """The ``export`` keys plus the flight altitude and whether trajectory.csv is written
    (``trajectory``, :func:`trajectory_wanted`), for ``write_outputs``, checked; with
    ``export.files`` null resolved for a single run (the exports are written) or a sweep's
    run (they are not: thousands of plans nobody flies cost a sixth of a 6-DOF run each)."""
    out = dict(OmegaConf.to_container(cfg.export, resolve=True))
    out["files"] = not sweep if out.get("files") is None else bool(out["files"])
    out["altitude_m"] = float(cfg.sim.altitude_m)
    out["trajectory"] = trajectory_wanted(cfg, sweep)
    checks = (("home_lat_deg", -90.0, 90.0), ("home_lon_deg", -180.0, 180.0))
    for key, lo, hi in checks:
        if not lo <= float(out[key]) <= hi:
            raise ParameterError(f"export.{key}={out[key]}: must be in [{lo:g}, {hi:g}] deg")
    if not float(out["waypoint_tolerance_m"]) > 0:
        raise ParameterError(
            f"export.waypoint_tolerance_m={out['waypoint_tolerance_m']}: must be > 0 [m]"
        )
    from .export.route import ENDS

    if out["end"] not in ENDS:
        raise ParameterError(f"export.end={out['end']}: unknown; allowed: {', '.join(ENDS)}")
    if not float(out["fence_margin_m"]) >= 0:
        raise ParameterError(f"export.fence_margin_m={out['fence_margin_m']}: must be >= 0 [m]")
    if not out["altitude_m"] > 0:
        raise ParameterError(f"sim.altitude_m={out['altitude_m']}: must be > 0 [m]")
    return out


def trajectory_wanted(cfg: DictConfig, sweep: bool) -> bool:
    """Whether a run writes trajectory.csv: ``trajectory``, with null resolved for a single
    run (it does) or a sweep's run (only one the sweep exports: every run with
    ``export_paths``, the paper scenario's run at ``export_trajectory_tau_s``; a 1 MB table
    per run cost an eighth of a 6-DOF run to write and filled the cache at 1 GB per
    1,000 runs). ``ParameterError`` for ``trajectory=false`` in a sweep that exports paths
    or an example run: those are read from the runs' trajectory.csv."""
    asked = cfg.get("trajectory")
    if not sweep:
        return asked is None or bool(asked)
    tau = cfg.get("export_trajectory_tau_s")
    paths = bool(cfg.get("export_paths"))
    if asked is not None and not asked and (paths or tau is not None):
        what = "export_paths=true" if paths else f"export_trajectory_tau_s={float(tau):g}"
        raise ParameterError(
            f"trajectory=false: this sweep exports from its runs' trajectory.csv ({what}); "
            "allowed: null or true, or the export turned off"
        )
    if asked is not None:
        return bool(asked)
    example = (
        tau is not None and abs(float(cfg.tau) - float(tau)) < 1e-9 and int(cfg.scenario.index) == 0
    )
    return paths or example


class RunDirError(ParameterError):
    """The run folder cannot take the run's files (unwritable, or a name there is a folder)."""


EXPORT_FILES = ("mission.geojson", "mission.plan", "mission.waypoints", "mission.kml")


def output_names(
    plot: bool, sixdof: bool, exports: bool = True, trajectory: bool = True
) -> tuple[str, ...]:
    """The ``OUTPUT_FILES`` a run writes: no PNGs without ``plot``, tracking.png on the 6-DOF,
    the ``EXPORT_FILES`` with ``exports`` (``export.files``), trajectory.csv with
    ``trajectory``."""
    return tuple(
        n
        for n in OUTPUT_FILES
        if (plot or not n.endswith(".png"))
        and (sixdof or n != "tracking.png")
        and (exports or n not in EXPORT_FILES)
        and (trajectory or n != "trajectory.csv")
    )


def check_run_dir(out_dir: Path, names: tuple[str, ...]) -> None:
    """Fail before flying if ``out_dir`` cannot take ``names``: each is absent or a file, and
    a file can be created there. ``RunDirError`` naming ``hydra.run.dir``."""
    for name in names:
        dest = out_dir / name
        if (dest.exists() or dest.is_symlink()) and not dest.is_file():
            raise RunDirError(
                f"hydra.run.dir={str(out_dir)!r}: {name} there is not a file (a folder or a "
                "broken link); allowed: a folder where the run's files can be written (remove "
                "it, or choose another hydra.run.dir)"
            )
    try:
        fd, probe = tempfile.mkstemp(prefix=".probe-", dir=out_dir)
        os.close(fd)
        os.unlink(probe)
    except OSError as ex:
        raise RunDirError(_run_dir_message(out_dir, ex)) from None


def _run_dir_message(where: Path | str, ex: OSError) -> str:
    name = Path(ex.filename).name if getattr(ex, "filename", None) else ""
    what = f"{name}: " if name and Path(ex.filename) != Path(where) else ""
    return (
        f"hydra.run.dir={str(where)!r}: cannot write the run's files there "
        f"({what}{ex.strerror or type(ex).__name__}); allowed: a folder you can write"
    )


def write_outputs(
    result: MissionResult,
    out_dir: Path,
    plot: bool = True,
    export: dict | None = None,
    warnings: list[str] | None = None,
) -> dict:
    """Write the run's files (``output_names``), all or none: every file is written into a
    staging folder inside ``out_dir`` first, and moved into place only when all are written;
    a move that fails puts back what was there. ``RunDirError`` when ``out_dir`` cannot take
    them (nothing of this run is left then). The exports' warnings (one line each: a
    mission that did not end at its exit, legs across a no-fly zone) go into ``warnings``."""
    summary = result.summary()
    export = {**DEFAULT_EXPORT, **(export or {})}
    exports = export["files"] is None or bool(export["files"])
    trajectory = bool(export["trajectory"])
    frame = result.to_frame() if (trajectory or plot or exports) else None
    sixdof = summary.get("sim") == "sixdof"
    names = output_names(plot, sixdof, exports, trajectory)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        check_run_dir(out_dir, names)
        stage = Path(tempfile.mkdtemp(prefix=".partial-", dir=out_dir))
    except OSError as ex:
        raise RunDirError(_run_dir_message(out_dir, ex)) from None
    temps = {name: stage / name for name in names}
    try:
        if trajectory:
            write_csv(frame, temps["trajectory.csv"])
        temps["summary.json"].write_text(json.dumps(summary, indent=2) + "\n")
        if plot:
            _plot(result, summary, frame, temps["mission.png"])
            if sixdof:
                from .plots import plot_tracking

                plot_tracking(frame, summary, temps["tracking.png"])
        notes = _export(result, summary, frame, export, temps) if exports else ()
        _commit(stage, out_dir, names)
    except OSError as ex:
        raise RunDirError(_run_dir_message(out_dir, ex)) from None
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    if warnings is not None:
        warnings.extend(notes)
    return summary


def _commit(stage: Path, out_dir: Path, names: tuple[str, ...]) -> None:
    """Move the staged files into ``out_dir``; on any failure undo the moves made so far and
    put back the files they replaced, then re-raise."""
    replaced: list[tuple[Path, Path]] = []
    placed: list[Path] = []
    try:
        for name in names:
            dest = out_dir / name
            if dest.exists() or dest.is_symlink():
                old = stage / f"old-{name}"
                os.replace(dest, old)
                replaced.append((old, dest))
            os.replace(stage / name, dest)
            placed.append(dest)
    except OSError:
        for dest in placed:
            dest.unlink(missing_ok=True)
        for old, dest in replaced:
            os.replace(old, dest)
        raise


DEFAULT_EXPORT = {
    **dataclasses.asdict(ExportConf()),
    "altitude_m": SimConf.altitude_m,
    "trajectory": True,
}


def _export(result: MissionResult, summary: dict, frame, export: dict, temps: dict) -> tuple:
    """Write mission.geojson, .plan, .waypoints and .kml into ``temps``; the warnings."""
    from . import export as ex
    from .airspace import build_no_fly
    from .export.kml import kml_text
    from .export.mavlink import lonlat, mav_items
    from .export.wpl import wpl_text

    sc = result.scenario
    lonlat_frame = ex.frame_for(sc.origin_lonlat, export["home_lat_deg"], export["home_lon_deg"])
    flown = frame[["x_m", "y_m"]].to_numpy()
    path = result.reference_xy if result.reference_xy is not None else flown
    no_fly = build_no_fly(sc)
    planned = frame[["x_plan_m", "y_plan_m"]].to_numpy() if summary.get("sim") == "sixdof" else None
    altitude = float(export["altitude_m"])
    doc = ex.geojson_document(
        lonlat_frame, result.region, no_fly, flown, result.covered, planned, summary, altitude
    )
    ex.write_geojson(doc, temps["mission.geojson"])
    mission = ex.build_mission(path, flown, result.region, no_fly, summary, export)
    items = mav_items(mission.route, lonlat_frame)
    plan = ex.plan_document(
        lonlat_frame,
        mission.route.home,
        items,
        sc.vehicle.speed_m_s,
        mission.fence,
        no_fly,
        mission.meta,
    )
    ex.write_json(plan, temps["mission.plan"])
    home = lonlat(lonlat_frame, mission.route.home)
    temps["mission.waypoints"].write_text(wpl_text(home, items))
    flying = [i for i in mission.route.items if i.xy is not None and i.kind != "land_start"]
    route_xy = [mission.route.home] + [i.xy for i in flying]
    areas = [
        ("Region", "region", result.region),
        ("No-fly zones", "no_fly", no_fly),
        ("Covered area", "covered", result.covered),
        ("Inclusion geofence", "fence", mission.fence),
    ]
    kml = kml_text(
        lonlat_frame,
        f"{sc_name(result)}: {summary.get('planner')}",
        route_xy,
        [0.0] + [i.alt_m for i in flying],
        ex.waypoints(flown[:, 0], flown[:, 1], 0.5),
        altitude,
        areas,
    )
    temps["mission.kml"].write_text(kml)
    return mission.warnings


def sc_name(result: MissionResult) -> str:
    return result.scenario.region_name.replace("_", " ")


def _plot(result: MissionResult, summary: dict, frame, path: Path) -> None:
    from .airspace import build_no_fly
    from .planners import registry
    from .plots import plot_mission

    how = registry.get(summary["planner"]).label(summary)
    title = (
        f"{sc_name(result)}: {how}, {summary['constraint']} constraint, {summary['power']} "
        f"power, {summary['sim']}\ncoverage {summary['coverage_pct']:.1f} %, exit distance "
        f"{summary['exit_distance_m']:.0f} m, {summary['duration_s']:.0f} s "
        f"({summary['end_reason']}){_wind_words(summary)}"
    )
    plot_mission(
        frame,
        result.region,
        result.covered,
        result.uncovered,
        result.scenario.exit_xy,
        title,
        path,
        planned=summary["sim"] != "kinematic",
        no_fly=build_no_fly(result.scenario),
        reference=result.reference_xy,
        wind_ne_m_s=result.scenario.wind.mean_ne_m_s,
    )


def _wind_words(summary: dict) -> str:
    """The wind for mission.png's title ('' in calm air)."""
    kind = summary.get("wind", "calm")
    if kind == "calm":
        return ""
    words = f", wind {summary['wind_speed_m_s']:g} m/s from {summary['wind_from_deg']:g} deg"
    if kind == "dryden":
        words += f" + {summary['wind_intensity']} turbulence (seed {summary['wind_seed']})"
    return words + ("" if summary.get("wind_aware") else ", planned as calm")


def _relative(path: Path) -> str:
    """``path`` relative to the working directory when it lies inside it (portable CSVs)."""
    path = path.resolve()
    try:
        return str(path.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _sweep_job(cfg: DictConfig, out_dir: Path) -> dict:
    """One job of a sweep: fly it (or take it from the verified cache) and record its row;
    never raise. The run is flown into a temporary cache entry under the key's lock, so a
    concurrent sweep needing the same run waits for it and a killed worker leaves nothing
    half-written; ``out_dir`` (Hydra's job folder) gets a copy."""
    from .airspace import build_region
    from .sweep import RunCache, SweepState, failed_row, job_columns, run_key, summary_row

    hc = HydraConfig.get()
    state, num = SweepState(Path(hc.sweep.dir)), int(hc.job.num)
    overrides = list(hc.overrides.task)
    state.mark_started(num)
    _injected_fault(overrides)
    results_dir, experiment = Path(cfg.results_dir), str(cfg.experiment_name)
    cache = RunCache(results_dir)
    hit, scenario = False, None
    try:
        scenario = build_scenario(cfg)
        sim = sim_settings(cfg)
        export = export_settings(cfg, sweep=True)
        build_region(scenario)
        key = run_key(scenario, {**sim, "export": export})  # the exports are cached too
        with cache.lock(key):
            summary = cache.get(key)  # None for a missing or damaged entry (logged)
            hit = summary is not None
            if not hit:
                with cache.build(key) as entry:
                    plot = bool(cfg.plot)  # null: no PNG in a sweep unless asked
                    framed = export["trajectory"] or plot or export["files"]  # a frame is made
                    result = fly(scenario, sim, coverage_samples=framed)
                    summary = write_outputs(result, entry, plot=plot, export=export)
            cache.restore(key, out_dir)
        row = {
            "experiment": experiment,
            "run_key": key,
            "status": "ok",
            "error": "",
            **summary_row(summary),
            "run_dir": _relative(cache.path(key)),
        }
    except Exception as ex:  # a failing run is recorded; the sweep goes on
        log.error("run failed: %s: %s", type(ex).__name__, ex)
        row = {"experiment": experiment, "run_key": "", **failed_row(cfg, ex, scenario)}
    try:
        for k, v in job_columns(cfg, overrides, state.meta.get("swept", [])).items():
            row.setdefault(k, v)
    except Exception as ex:
        log.warning("no swept-key columns for this job: %s: %s", type(ex).__name__, ex)
    row.update(job=num, cached=hit)
    state.append_row(row)
    return row


def _injected_fault(overrides: list[str]) -> None:
    """Fault injection for the tests: a job whose overrides include the one named by
    ``UAVCOVER_TEST_KILL_JOB`` kills its own worker process, as the OOM killer would."""
    target = os.environ.get("UAVCOVER_TEST_KILL_JOB")
    if target and target in overrides:
        import signal

        os.kill(os.getpid(), signal.SIGKILL)


def _remove_run_dir(out_dir: Path) -> None:
    """Remove what Hydra wrote for a run that never started (config copies and log).

    The run folder goes if that leaves it empty, and so do the empty date folders above it
    inside the default ``outputs/`` tree; nothing else is touched.
    """
    shutil.rmtree(out_dir / ".hydra", ignore_errors=True)
    for f in out_dir.glob("*.log"):
        if f.is_file():
            f.unlink(missing_ok=True)
    default_root = (Path.cwd() / "outputs").resolve()
    d = out_dir.resolve()
    while True:
        try:
            d.rmdir()
        except OSError:
            return
        if d == default_root or default_root not in d.parents:
            return
        d = d.parent


@hydra.main(config_path=CONF_DIR, config_name="config", version_base=None)
def _app(cfg: DictConfig) -> dict:
    out_dir = Path(HydraConfig.get().runtime.output_dir)
    if HydraConfig.get().mode == RunMode.MULTIRUN:
        return _sweep_job(cfg, out_dir)
    try:
        export = export_settings(cfg)
        plot = cfg.plot is None or bool(cfg.plot)  # null: a single run draws its PNGs
        names = output_names(plot, cfg.sim.kind == "sixdof", export["files"], export["trajectory"])
        check_run_dir(out_dir, names)
        result = run_mission_from_config(cfg)
        notes: list[str] = []
        summary = write_outputs(result, out_dir, plot=plot, export=export, warnings=notes)
    except ParameterError as ex:
        _remove_run_dir(out_dir)
        _fail(str(ex))  # SystemExit passes Hydra's job runner, which would log a traceback
    for key in unread_planner_keys(cfg):  # e.g. a lane direction given to rhc
        sys.stderr.write(
            f"uavcover: warning: {key} has no effect: planner={cfg.planner.kind} does not read it\n"
        )
    log.info(
        "coverage %.1f %%, exit distance %.1f m, %s, %d steps, %.2f s wall -> %s",
        summary["coverage_pct"],
        summary["exit_distance_m"],
        summary["end_reason"],
        summary["steps"],
        summary["wall_time_s"],
        out_dir,
    )
    if summary["end_reason"] not in NORMAL_ENDS:  # one line: it says the mission stopped
        sys.stderr.write(f"uavcover: warning: {_abnormal_end(result, summary)}\n")
        raise SystemExit(EXIT_ABNORMAL_END)
    for note in notes:  # the mission ended short of its exit, legs across a no-fly zone
        sys.stderr.write(f"uavcover: warning: {note}\n")
    if summary["no_fly_violation_m"] > 0.0:  # the hard constraint broken in flight
        sys.stderr.write(
            f"uavcover: warning: the flown path entered a no-fly zone for "
            f"{summary['no_fly_violation_m']:.1f} m (no_fly_violation_m); files written; exit "
            f"status {EXIT_ABNORMAL_END}\n"
        )
        raise SystemExit(EXIT_ABNORMAL_END)
    return summary


def _abnormal_end(result: MissionResult, summary: dict) -> str:
    """One line on why the mission ended before its exit or its budget."""
    sc = result.scenario
    left = 100.0 * summary["energy_left_j"] / summary["energy_budget_j"]
    at = f"at t = {summary['duration_s']:.1f} s with {left:.0f} % of the battery left"
    if summary["end_reason"] == "max_steps":
        what = (
            f"the mission stopped at mission.max_steps={sc.step_limit} steps {at}, before "
            "reaching the exit or spending its budget; raise mission.max_steps or leave it null "
            "(derived from the budget)"
        )
    elif summary["end_reason"] == "stall":
        what = (
            f"the aircraft stalled (angle of attack above the airframe's stall angle) {at}; the "
            "mission ended there"
        )
    else:
        what = f"the mission ended by {summary['end_reason']} {at}"
    return f"{what}; files written; exit status {EXIT_ABNORMAL_END}"


def _null_group(ex: BaseException, argv: list[str]) -> str | None:
    """The one line for a config group set to null (``planner=null``), which Hydra rejects
    with a bare ValueError naming no key, or None if ``ex`` is something else."""
    if "Config group override must be a string or a list" not in str(ex):
        return None
    for arg in argv:
        key, sep, value = arg.lstrip("+~").partition("=")
        group = Path(CONF_DIR) / key
        if sep and value.strip().lower() in ("null", "~") and group.is_dir():
            options = ", ".join(sorted(p.stem for p in group.glob("*.yaml")))
            return f"{key}={value.strip()}: a config group needs an option; allowed: {options}"
    return None


def _run_dir_failure(ex: BaseException) -> str | None:
    """The one line for Hydra failing to set up the run folder (create it, open its log, or
    save its config copies), or None if ``ex`` is something else. What Hydra made is removed."""
    err = ex
    while err is not None and not isinstance(err, OSError):
        err = err.__cause__ or err.__context__
    if err is None or not getattr(err, "filename", None):
        return None
    if not isinstance(ex, OSError) and "Unable to configure handler" not in str(ex):
        return None
    path = Path(err.filename)
    if path.suffix == ".log":
        run_dir = path.parent
    elif ".hydra" in path.parts:
        run_dir = Path(*path.parts[: path.parts.index(".hydra")])
    else:
        run_dir = None  # the folder itself could not be made
    if run_dir is not None and run_dir.is_dir():
        _remove_run_dir(run_dir)
    return _run_dir_message(run_dir if run_dir is not None else path, err)


def _one_line(ex: BaseException) -> str:
    """The first meaningful line of a Hydra/OmegaConf error, with the options it offers."""
    if isinstance(ex, OverrideParseException):
        return (
            f"cannot parse override {ex.override!r}: {_parse_reason(ex.message)}; quote a value "
            "with spaces, commas or brackets: region=\"'POLYGON ((0 0, 9 0, 9 9, 0 0))'\""
        )
    if isinstance(ex, MissingConfigException) and ex.missing_cfg_file:
        group, _, option = str(ex.missing_cfg_file).rpartition("/")
        options = ", ".join(sorted(ex.options or []))
        if group:
            return f"{group}={option}: unknown option; allowed: {options}"
    text = [ln.strip() for ln in str(ex).strip().splitlines() if ln.strip()]
    first = text[0] if text else type(ex).__name__
    if first.endswith(":") and len(text) > 1:
        first = f"{first} {text[1]}"
    cause = ex.__cause__
    if isinstance(cause, OmegaConfBaseException):
        detail = str(cause).strip().splitlines()
        if detail:
            first = f"{first} ({detail[0]})"
    return first


def _parse_reason(message: str) -> str:
    lines = [ln.strip() for ln in message.splitlines() if ln.strip() and not ln.startswith("See ")]
    return lines[-1] if lines else "syntax error"


def _shows_config(args: list[str]) -> bool:
    """True when Hydra is asked to print the config (``--cfg``/``-c``, any type)."""
    return any(a in ("--cfg", "-c") or a.startswith("--cfg=") for a in args)


def _app_with_annotated_config() -> None:
    """Run Hydra's ``--cfg`` printing, each key's unit and meaning appended as a comment."""
    from .keyhelp import annotate_yaml

    out = io.StringIO()
    try:
        with contextlib.redirect_stdout(out):
            _app()
    finally:
        sys.stdout.write(annotate_yaml(out.getvalue()))


def main(argv: list[str] | None = None) -> None:
    """Console entry point: run the Hydra app; bad input exits 2 with one line."""
    from .keyhelp import register_resolver

    register_configs()
    register_resolver()  # ${uavcover_keys:} of the --help template
    os.environ["HYDRA_FULL_ERROR"] = "1"  # let errors reach us instead of Hydra's printer
    if argv is not None:
        sys.argv = [sys.argv[0], *argv]
    try:
        if _shows_config(sys.argv[1:]):
            _app_with_annotated_config()
        else:
            _app()
    except ParameterError as ex:
        _fail(str(ex))
    except (
        MissingConfigException,
        ConfigCompositionException,
        OverrideParseException,
        OmegaConfBaseException,
    ) as ex:
        _fail(_one_line(ex))
    except (OSError, ValueError) as ex:  # Hydra setting up the run folder
        message = _run_dir_failure(ex) or _null_group(ex, sys.argv[1:])
        if message is None:
            raise
        _fail(message)
    from .sweep import LAST_SWEEP

    if LAST_SWEEP.get("failed"):
        sys.stderr.write(
            f"uavcover: {len(LAST_SWEEP['failed'])} run(s) of "
            f"{LAST_SWEEP['experiment']} failed: " + "; ".join(LAST_SWEEP["failed"]) + "\n"
        )
        raise SystemExit(1)
    if LAST_SWEEP.get("early"):  # every run flew, but some ended before exit or budget
        sys.stderr.write(
            f"uavcover: warning: {len(LAST_SWEEP['early'])} run(s) of "
            f"{LAST_SWEEP['experiment']} ended before the exit or their budget: "
            + "; ".join(LAST_SWEEP["early"])
            + f"; exit status {EXIT_ABNORMAL_END}\n"
        )
        raise SystemExit(EXIT_ABNORMAL_END)
    if LAST_SWEEP.get("entered"):  # every run flew, but some crossed a no-fly zone
        runs = LAST_SWEEP["entered"]
        named = "; ".join(runs[:SWEEP_NAMED]) + (
            f"; and {len(runs) - SWEEP_NAMED} more (no_fly_violation_m in the table)"
            if len(runs) > SWEEP_NAMED
            else ""
        )
        sys.stderr.write(
            f"uavcover: warning: {len(runs)} run(s) of {LAST_SWEEP['experiment']} entered a "
            f"no-fly zone: {named}; exit status {EXIT_ABNORMAL_END}\n"
        )
        raise SystemExit(EXIT_ABNORMAL_END)


def _fail(message: str) -> None:
    sys.stderr.write(f"uavcover: error: {message}\n")
    raise SystemExit(EXIT_BAD_INPUT)


if __name__ == "__main__":
    main()
