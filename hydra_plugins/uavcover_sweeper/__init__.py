"""uavcover's sweeper: Hydra's basic sweeper (the cartesian product of the axes), plus

- **every job validated before any flies, cheaply.** Hydra's basic sweeper composes every
  job's config in turn in the launching process (``validate_batch_is_legal``), which on a
  2-core machine costs as much as short runs and capped the parallel speed-up near 1.4x.
  Here a full compose happens once per distinct combination of config-group choices
  (``planner=rhc,zigzag`` x ``tau=range(2,11)``: two), and each job's value overrides are
  applied to a copy of its combination's config with Hydra's own override code: the same
  errors (unknown option or key, wrong type) for every job, before anything is written.
- **a folder of its own per invocation.** The sweep claims ``hydra.sweep.dir`` with a lock;
  if another live sweep holds it, this one takes ``<dir>-2`` (``-3``, ...) and tells its
  jobs. Its rows and bookkeeping live there (``uavcover.sweep.SweepState``).
- **sweeps that finish.** A launch that raises because a worker died (joblib's
  ``TerminatedWorkerError`` when the OS kills a worker, e.g. out of memory; the same for any
  launcher) costs only the jobs that had started and not finished: the rest are launched
  again, and each such job is retried once, alone, so that a neighbour that shared the dead
  pool is not blamed. A job that dies again becomes a failed row; the others finish.
- **jobs composed cheaply in the workers.** Each job's config comes from
  ``loader.SweepConfigLoader``: a full compose once per distinct set of config-group
  choices and worker, checked against Hydra's own, then the job's values applied to a copy
  (on the joblib launcher, to the worker's one working copy: ``load_job_config``).
- **jobs run leanly on the joblib launcher.** ``joblib_jobs`` runs each job as Hydra's
  ``run_job`` does, setting the Hydra config once instead of three times and returning no
  config copies (the rows come from the sweep's state): ~45 ms less per job, in the worker
  and in the launching process (a 2-job sweep of 54 6-DOF runs: 18.2 s -> 15.3 s).
- **workers released at the end.** On the joblib launcher the workers are killed, idle,
  once every job has run, not shut down one by one by loky as the command exits.
- **progress and the table.** A bar with ETA on stderr while the jobs fly, then the
  sweep's table (``uavcover.sweep.finish``) and a summary over the axes swept.
"""

import copy
import itertools
import sys
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from filelock import FileLock, Timeout
from hydra._internal.config_loader_impl import ConfigLoaderImpl
from hydra._internal.core_plugins.basic_sweeper import BasicSweeper, BasicSweeperConf
from hydra.core.config_store import ConfigStore
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.types import HydraContext
from omegaconf import OmegaConf


@dataclass
class UavcoverSweeperConf(BasicSweeperConf):
    _target_: str = "hydra_plugins.uavcover_sweeper.UavcoverSweeper"


class UavcoverSweeper(BasicSweeper):
    """The basic sweeper, validating every job cheaply, retrying jobs whose worker died."""

    def setup(self, *, hydra_context: HydraContext, task_function, config) -> None:
        """The basic sweeper's, with the launcher's jobs composed by ``SweepConfigLoader``
        (:mod:`.loader`: Hydra's config for every job, composed in full only once per
        distinct set of config-group choices in each worker)."""
        from .loader import SweepConfigLoader

        context = HydraContext(
            config_loader=SweepConfigLoader(hydra_context.config_loader),
            callbacks=hydra_context.callbacks,
        )
        super().setup(hydra_context=context, task_function=task_function, config=config)

    def sweep(self, arguments: list[str]) -> Any:
        from uavcover import sweep as sw
        from uavcover.progress import SweepProgress
        from uavcover.result import NORMAL_ENDS

        assert self.config is not None and self.launcher is not None
        started = time.time()
        parser = OverridesParser.create(config_loader=self.hydra_context.config_loader)
        overrides = parser.parse_overrides([*self._parse_config(), *arguments])
        overrides += parser.parse_overrides(self.scenario_axis(overrides))
        jobs = [list(j) for batch in self.split_arguments(overrides, None) for j in batch]
        swept = list(dict.fromkeys(o.key_or_group for o in overrides if o.is_sweep_override()))
        self.validate_jobs(jobs)  # raises before anything is written
        from uavcover.cli import trajectory_wanted

        trajectory_wanted(self.config, sweep=True)  # trajectory=false beside an export

        results_dir = Path(str(self.config.results_dir))
        experiment = str(self.config.experiment_name)
        sweep_dir, dir_lock = self.claim_dir(Path(str(self.config.hydra.sweep.dir)))
        extra = []
        if sweep_dir != Path(str(self.config.hydra.sweep.dir)):
            print(
                f"[{experiment}] {self.config.hydra.sweep.dir} is in use by another sweep; "
                f"this one uses {sweep_dir}",
                file=sys.stderr,
                flush=True,
            )
            extra = [f"hydra.sweep.dir='{sweep_dir}'"]
        try:
            OmegaConf.save(self.config, sweep_dir / "multirun.yaml")
            state = sw.SweepState(sweep_dir)
            state.start({"experiment": experiment, "swept": swept, "jobs": len(jobs)})
            with SweepProgress(experiment, len(jobs), state.rows_since):
                order = self.launch_all(jobs, extra, state, swept, experiment)
            self.release_workers()
            frame, table = sw.finish(
                state,
                results_dir,
                experiment,
                started,
                order,
                self.config.get("export_trajectory_tau_s"),
                bool(self.config.get("export_paths")),
            )
            name = table.stem
            print(sw.summary_table(frame, name, swept), file=sys.stderr)
            print(
                f"[{name}] {len(frame)} runs in {time.time() - started:.1f} s -> {table}",
                file=sys.stderr,
                flush=True,
            )
            failed = frame[frame["status"] != "ok"] if len(frame) else frame
            sw.LAST_SWEEP.clear()
            sw.LAST_SWEEP.update(
                experiment=name,
                table=str(table),
                failed=[
                    f"{r.get('overrides') or 'tau=' + str(r.get('tau_s'))}: {r['error']}"
                    for _, r in failed.iterrows()
                ],
                early=[
                    f"{r.get('overrides') or 'tau=' + str(r.get('tau_s'))}: {r['end_reason']}"
                    for _, r in frame.iterrows()
                    if r.get("status") == "ok" and r.get("end_reason") not in NORMAL_ENDS
                ],
                entered=[
                    f"{r.get('overrides') or 'tau=' + str(r.get('tau_s'))}: "
                    f"{float(r['no_fly_violation_m']):.1f} m"
                    for _, r in frame.iterrows()
                    if r.get("status") == "ok" and float(r.get("no_fly_violation_m") or 0.0) > 0.0
                ],
            )
        finally:
            dir_lock.release()
        return []

    def scenario_axis(self, overrides) -> list[str]:
        """``scenario.index=range(0,N)`` when ``scenario.count`` = N > 1 and the index is
        not swept already: every job flies scenarios 0, ..., N - 1 (uavcover/scenarios.py)."""
        from uavcover.config import whole_number

        count = whole_number(self.config.scenario.count, "scenario.count", 1)
        if count == 1 or any(o.key_or_group == "scenario.index" for o in overrides):
            return []
        return [f"scenario.index=range(0,{count})"]

    # -- validation ---------------------------------------------------------------------

    def validate_jobs(self, jobs: list[list[str]]) -> None:
        """Every job's config composes: one full compose per distinct set of config-group
        overrides, then each job's value overrides applied to a copy of it with Hydra's own
        override code (the step Hydra's compose ends with); a job that adds or deletes a
        key is checked against the schema (``config.check_keys``)."""
        from uavcover.config import check_keys

        loader = self.hydra_context.config_loader
        parser = OverridesParser.create(config_loader=loader)
        groups: dict[str, bool] = {}
        choices = self.config.hydra.runtime.choices

        def is_group(key: str) -> bool:
            if key not in groups:
                groups[key] = "/" in key or key in choices or bool(loader.get_group_options(key))
            return groups[key]

        bases: dict[tuple[str, ...], Any] = {}
        scratch: dict[tuple[str, ...], Any] = {}
        for job in jobs:
            parsed = parser.parse_overrides(job)
            group = tuple(o.input_line for o in parsed if is_group(o.key_or_group))
            values = [o for o in parsed if not is_group(o.key_or_group)]
            if group not in bases:
                bases[group] = loader.load_sweep_config(self.config, list(group))
            if not values:
                continue
            # every job of a group sets the same keys, so plain assignments can share one
            # copy of the group's config; an add (+) or delete (~) gets a fresh copy
            plain = all(not (o.is_add() or o.is_force_add() or o.is_delete()) for o in values)
            if plain:
                if group not in scratch:
                    scratch[group] = copy.deepcopy(bases[group])
                target = scratch[group]
            else:
                target = copy.deepcopy(bases[group])
            ConfigLoaderImpl._apply_overrides_to_config(values, target)
            if not plain:  # a key added or deleted: the schema must still hold (a typo, say)
                check_keys(OmegaConf.to_container(target, resolve=False))

    def job_config(self, job: list[str]):
        """One job's composed config (as its worker composes it)."""
        return self.hydra_context.config_loader.load_sweep_config(self.config, list(job))

    # -- folders ------------------------------------------------------------------------

    @staticmethod
    def claim_dir(base: Path) -> tuple[Path, FileLock]:
        """``base``, or the first ``base-N`` that no live sweep holds, with its lock held."""
        from uavcover.sweep import STATE

        for n in itertools.count(1):
            d = base if n == 1 else base.with_name(f"{base.name}-{n}")
            (d / STATE).mkdir(parents=True, exist_ok=True)
            lock = FileLock(str(d / STATE / "sweep.lock"))
            try:
                lock.acquire(timeout=0)
            except Timeout:
                continue
            return d, lock
        raise AssertionError("unreachable")

    # -- launching ----------------------------------------------------------------------

    def size_batches(self, jobs: int) -> None:
        """On Hydra's joblib launcher with ``batch_size: auto`` (its default), send the
        workers their jobs in batches of ``batch_jobs(jobs, workers)``.

        Each joblib task carries the launcher's whole Hydra context (the config, the config
        loader, the plugin registry), pickled in the parent and unpickled in the worker: for
        a 6-DOF run of ~0.4 s, a sixth of its time. A batch pickles that context once for
        all its jobs. joblib's own ``auto`` batches only tasks shorter than ~0.2 s, so it
        never batches these. Any other launcher, or an explicit ``batch_size``, is left as
        it is."""
        from joblib import effective_n_jobs

        options = getattr(self.launcher, "joblib", None)  # JoblibLauncher's joblib kwargs
        if not isinstance(options, dict):
            return
        asked = OmegaConf.select(self.config, "hydra.launcher.batch_size", default="auto")
        if str(asked) == "auto":  # the config as given (``options`` holds what we set)
            options["batch_size"] = batch_jobs(jobs, effective_n_jobs(options.get("n_jobs")))

    def launch(self, jobs: list[list[str]], initial_job_idx: int) -> None:
        """Launch ``jobs`` on the launcher; on Hydra's joblib launcher (not a subclass of
        it, which may run its jobs its own way) each job run leanly (:mod:`.joblib_jobs`:
        the Hydra config set once, no config copies in the job's return)."""
        kind = type(self.launcher)  # by name: Hydra's plugin scan may load a module twice
        if (kind.__module__, kind.__qualname__) == JOBLIB_LAUNCHER:
            from .joblib_jobs import launch

            launch(self.launcher, jobs, initial_job_idx)
        else:
            self.launcher.launch(jobs, initial_job_idx=initial_job_idx)

    def release_workers(self) -> None:
        """On Hydra's joblib launcher, stop its workers once every job has run: killed idle
        rather than left to loky's exit handler, which shuts each down in turn as the
        command exits (~0.6 s a sweep, after its table is written)."""
        kind = type(self.launcher)
        if (kind.__module__, kind.__qualname__) != JOBLIB_LAUNCHER:
            return
        from joblib.externals.loky import reusable_executor

        executor = reusable_executor._executor  # joblib's workers (None before the first)
        if executor is not None:
            executor.shutdown(wait=True, kill_workers=True)

    def launch_all(self, jobs, extra, state, swept, experiment) -> dict[int, int]:
        """Launch every job; relaunch what a dead worker took with it. Returns the map from
        Hydra job number to the job's place in the sweep."""
        from uavcover.sweep import failed_row, job_columns

        order: dict[int, int] = {}
        deaths: Counter[int] = Counter()
        pending = list(range(len(jobs)))
        next_num = 0
        while pending:
            fresh = [i for i in pending if deaths[i] == 0]
            group = fresh or pending[:1]  # a job whose worker died runs again alone
            nums = {next_num + k: i for k, i in enumerate(group)}
            order.update(nums)
            error: BaseException | None = None
            self.size_batches(len(group))
            try:
                self.launch([jobs[i] + extra for i in group], next_num)
            except Exception as ex:  # noqa: BLE001 (a dead worker, whatever the launcher)
                error = ex
            next_num += len(group)
            done = {order[int(r["job"])] for r in state.rows() if int(r.get("job", -1)) in order}
            ran = {nums[int(s["job"])] for s in state.started() if int(s["job"]) in nums}
            lost = [i for i in group if i not in done and (error is None or i in ran)]
            if error is not None and not lost:
                raise error  # not a worker's death: nothing of ours had started
            why = _death(error)
            for i in lost:
                deaths[i] += 1
                if deaths[i] == 1:
                    print(
                        f"[{experiment}] the worker running {_label(jobs[i], swept)} died "
                        f"({why}); it runs again, alone",
                        file=sys.stderr,
                        flush=True,
                    )
                    continue
                cfg = self.job_config(jobs[i])
                row = {
                    "experiment": experiment,
                    "run_key": "",
                    **failed_row(cfg, f"worker died twice running this job ({why})"),
                }
                for k, v in job_columns(cfg, jobs[i], swept).items():
                    row.setdefault(k, v)
                row["job"] = max(k for k, v in order.items() if v == i)
                state.append_row(row)
                done.add(i)
            pending = [i for i in pending if i not in done]
        return order


JOBLIB_LAUNCHER = ("hydra_plugins.hydra_joblib_launcher.joblib_launcher", "JoblibLauncher")
"""Hydra's joblib launcher (module, class), which ``UavcoverSweeper.launch`` runs leanly."""

BATCHES_PER_WORKER = 6
"""``batch_jobs`` cuts a launch into at least this many batches per worker, so that the
last batches, flown while the other worker may be idle, are short."""
MAX_BATCH = 12
"""The most jobs in one batch: a batch is also what a dead worker takes with it, and the
progress bar moves a batch at a time per worker."""


def batch_jobs(jobs: int, workers: int) -> int:
    """The jobs per joblib batch for a launch of ``jobs`` on ``workers``: 1 for a short
    launch, else at least ``BATCHES_PER_WORKER`` batches per worker, at most ``MAX_BATCH``."""
    return max(1, min(MAX_BATCH, jobs // (max(1, workers) * BATCHES_PER_WORKER)))


def _death(error: BaseException | None) -> str:
    """One line on how a job was lost (the exit codes when joblib names them)."""
    if error is None:
        return "the launcher returned no result for it"
    lines = [ln.strip() for ln in str(error).splitlines() if ln.strip()]
    codes = [ln for ln in lines if "exit code" in ln.lower()]
    return f"{type(error).__name__}: {codes[-1] if codes else (lines[0] if lines else '')}"


def _label(job: list[str], swept: list[str]) -> str:
    from uavcover.sweep import override_key

    mine = [o for o in job if override_key(o) in swept]
    return " ".join(mine) or " ".join(job)


ConfigStore.instance().store(
    group="hydra/sweeper", name="uavcover", node=UavcoverSweeperConf, provider="uavcover"
)
