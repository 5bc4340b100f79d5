"""Hydra's joblib launcher, each job run leanly: what the sweeper launches on it.

A job on Hydra's joblib launcher costs ~75 ms of Hydra's own work in the worker before and
after the mission (a 6-DOF mission is 150-700 ms), most of it copies of the job's config:
``execute_job`` and ``run_job`` set the Hydra config three times (each a copy of the Hydra
node, ~6 ms), copy the whole config for the task (~9 ms) and the Hydra config again for the
job's return (~5 ms), and the return, both configs in it, is pickled back to the launching
process (~10 ms, and as much again to unpickle it there, on a core the workers need).
uavcover's sweeper reads its rows from the sweep's own state (``uavcover.sweep.SweepState``),
never from the returns.

The job's config is the loader's working copy for its composition
(``SweepConfigLoader.load_job_config``: no deep copy a job), and the task's config is a copy
of it without the Hydra node (``_without_hydra``), not a copy of all of it less the node.

``launch`` is ``hydra_joblib_launcher._core.launch`` (the same logging, loky backend and
joblib options) with ``execute_job`` in the workers: the launcher's config loader composes
the job's config, and ``run_job`` does what Hydra's ``run_job`` does (the job's id and
number, its output folder, the working directory, job logging, the ``.hydra`` copies when
``hydra.output_subdir`` is set, ``hydra.job.env_set``, the callbacks, the task on the config
without its Hydra node, a failure caught into the return), setting the Hydra config once
and returning the status, return value, overrides, task name and working folder without the
config copies. tests/test_sweep_jobs.py checks that a task sees the same config and the same
Hydra config both ways.
"""

from __future__ import annotations

import copy
import logging
import os
from collections.abc import Sequence
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from hydra.core.singleton import Singleton
from hydra.core.utils import (
    JobReturn,
    JobRuntime,
    JobStatus,
    _flush_loggers,
    _save_config,
    configure_log,
    env_override,
    filter_overrides,
    setup_globals,
)
from omegaconf import DictConfig, OmegaConf, open_dict, read_write

log = logging.getLogger(__name__)


def execute_job(
    idx: int, overrides: Sequence[str], hydra_context, config: DictConfig, task_function, state
) -> JobReturn:
    """One job in a worker: ``hydra_joblib_launcher._core.execute_job``, with ``run_job``."""
    setup_globals()
    Singleton.set_state(state)
    loader = hydra_context.config_loader
    load = getattr(loader, "load_job_config", loader.load_sweep_config)  # ours: no copy
    cfg = load(config, list(overrides))
    return run_job(idx, cfg, hydra_context, task_function)


def run_job(idx: int, cfg: DictConfig, hydra_context, task_function) -> JobReturn:
    """Hydra's ``run_job`` for a sweep's job ``idx`` on its composed config ``cfg`` (the
    loader's own copy, changed in place), with one Hydra config set and a lean return."""
    with open_dict(cfg):
        cfg.hydra.job.id = f"{cfg.hydra.job.name}_{idx}"
        cfg.hydra.job.num = idx
    old_cwd, orig_hydra_cfg = os.getcwd(), HydraConfig.instance().cfg
    HydraConfig.instance().set_config(cfg)  # the folder's keys may read ${hydra:...}
    output_dir = os.path.join(
        str(OmegaConf.select(cfg, "hydra.sweep.dir")),
        str(OmegaConf.select(cfg, "hydra.sweep.subdir")),
    )
    hydra_cfg = HydraConfig.instance().cfg
    for node in (cfg.hydra.runtime, hydra_cfg.hydra.runtime):  # the job's and the set copy
        with read_write(node), open_dict(node):
            node.output_dir = os.path.abspath(output_dir)
    chdir = bool(hydra_cfg.hydra.job.chdir)  # null is false from version_base 1.2 on
    try:
        ret = JobReturn()
        task_cfg = _without_hydra(cfg)
        ret.overrides = OmegaConf.to_container(cfg.hydra.overrides.task)
        Path(output_dir).mkdir(parents=True, exist_ok=True)
        if chdir:
            os.chdir(output_dir)
        ret.working_dir = os.getcwd()
        configure_log(cfg.hydra.job_logging, cfg.hydra.verbose)
        if cfg.hydra.output_subdir is not None:
            hydra_output = Path(cfg.hydra.runtime.output_dir) / str(cfg.hydra.output_subdir)
            _save_config(task_cfg, "config.yaml", hydra_output)
            _save_config(hydra_cfg, "hydra.yaml", hydra_output)
            _save_config(cfg.hydra.overrides.task, "overrides.yaml", hydra_output)
        callbacks = hydra_context.callbacks
        with env_override(hydra_cfg.hydra.job.env_set):
            callbacks.on_job_start(config=cfg, task_function=task_function)
            try:
                ret.return_value = task_function(task_cfg)
                ret.status = JobStatus.COMPLETED
            except Exception as ex:  # noqa: BLE001 (as Hydra's: the return carries it)
                ret.return_value = ex
                ret.status = JobStatus.FAILED
        ret.task_name = JobRuntime.instance().get("name")
        _flush_loggers()
        callbacks.on_job_end(config=cfg, job_return=ret)
        return ret
    finally:
        HydraConfig.instance().cfg = orig_hydra_cfg
        if chdir:
            os.chdir(old_cwd)


def _without_hydra(cfg: DictConfig) -> DictConfig:
    """A deep copy of ``cfg`` without its Hydra node, as Hydra's ``run_job`` makes the task's
    config (a deep copy of it all, then the node deleted), without copying the node: it is
    two thirds of the config (~5 ms of a 7 ms copy). The node is lifted out of the config's
    content for the copy and put back, the config otherwise untouched."""
    content = cfg.__dict__["_content"]
    if not isinstance(content, dict) or "hydra" not in content:
        task_cfg = copy.deepcopy(cfg)
        with read_write(task_cfg), open_dict(task_cfg):
            del task_cfg["hydra"]
        return task_cfg
    keys = list(content)
    node = content.pop("hydra")
    try:
        return copy.deepcopy(cfg)
    finally:
        content["hydra"] = node
        for k in keys:  # its place among the keys, as it was
            content[k] = content.pop(k)


def launch(launcher, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> list:
    """``hydra_joblib_launcher._core.launch`` with this module's ``execute_job``."""
    from hydra_plugins.hydra_joblib_launcher._core import process_joblib_cfg
    from joblib import Parallel, delayed

    setup_globals()
    assert launcher.config is not None
    assert launcher.task_function is not None
    assert launcher.hydra_context is not None

    configure_log(launcher.config.hydra.hydra_logging, launcher.config.hydra.verbose)
    sweep_dir = Path(str(launcher.config.hydra.sweep.dir))
    sweep_dir.mkdir(parents=True, exist_ok=True)

    joblib_cfg = launcher.joblib
    joblib_cfg["backend"] = "loky"  # as Hydra's: its threading backend cannot run Hydra
    process_joblib_cfg(joblib_cfg)
    log.info(
        "Joblib.Parallel(%s) is launching %d jobs",
        ",".join(f"{k}={v}" for k, v in joblib_cfg.items()),
        len(job_overrides),
    )
    log.info("Launching jobs, sweep output dir : %s", sweep_dir)
    for idx, overrides in enumerate(job_overrides):
        log.info("\t#%d : %s", idx, " ".join(filter_overrides(overrides)))

    singleton_state = Singleton.get_state()
    runs = Parallel(**joblib_cfg)(
        delayed(execute_job)(
            initial_job_idx + idx,
            overrides,
            launcher.hydra_context,
            launcher.config,
            launcher.task_function,
            singleton_state,
        )
        for idx, overrides in enumerate(job_overrides)
    )
    assert isinstance(runs, list)
    return runs
