"""A job run leanly on the joblib launcher (``joblib_jobs.execute_job``) sees exactly what
Hydra's own ``execute_job`` shows it: the same config, the same Hydra config, the same
folder and working directory, and returns the same status, value and bookkeeping."""

import os

import pytest
from hydra import compose, initialize_config_dir
from hydra._internal.callbacks import Callbacks
from hydra.core.global_hydra import GlobalHydra
from hydra.core.hydra_config import HydraConfig
from hydra.core.singleton import Singleton
from hydra.core.utils import JobStatus
from hydra.types import HydraContext
from hydra_plugins.hydra_joblib_launcher import _core as hydras
from omegaconf import OmegaConf

from hydra_plugins.uavcover_sweeper import joblib_jobs
from uavcover.cli import CONF_DIR
from uavcover.config import register_configs

RESOLVED = ("runtime.output_dir", "job.id", "job.num", "sweep.dir", "sweep.subdir", "job.chdir")
"""Keys of the Hydra config a task reads resolved (the rest is compared as written: the help
template needs the app's own resolver)."""


def seen(cfg):
    """What a task sees: its config, resolved, the Hydra config, and where it runs."""
    h = HydraConfig.get()
    hydra_cfg = OmegaConf.to_container(h) | {k: OmegaConf.select(h, k) for k in RESOLVED}
    return OmegaConf.to_container(cfg, resolve=True), hydra_cfg, os.getcwd(), os.environ.get("X")


def fails(cfg):
    raise ValueError(f"tau={cfg.tau}")


@pytest.mark.parametrize("chdir", ["false", "true"])
@pytest.mark.parametrize("task", [seen, fails])
def test_a_lean_job_sees_and_returns_what_hydras_job_does(tmp_path, chdir, task):
    register_configs()
    where = os.getcwd()
    with initialize_config_dir(config_dir=CONF_DIR, version_base=None):
        loader = GlobalHydra.instance().config_loader()
        master = compose(
            "config",
            overrides=[
                "experiment=fig12",
                f"hydra.sweep.dir={tmp_path}",
                f"hydra.job.chdir={chdir}",
                "+hydra.job.env_set.X=1",
            ],
            return_hydra_config=True,
        )
        context = HydraContext(config_loader=loader, callbacks=Callbacks(master))
        state = Singleton.get_state()
        job = ["tau=4", "scenario.index=3"]
        want = hydras.execute_job(7, job, context, master, task, state)
        got = joblib_jobs.execute_job(7, job, context, master, task, state)
    assert os.getcwd() == where  # both went back where they started
    assert got.status == want.status == (JobStatus.FAILED if task is fails else JobStatus.COMPLETED)
    assert (got.overrides, got.task_name, got.working_dir) == (
        want.overrides,
        want.task_name,
        want.working_dir,
    )
    if chdir == "true":
        assert got.working_dir == str(tmp_path / "7")
    if want.status == JobStatus.COMPLETED:
        assert got.return_value == want.return_value
        assert got.return_value[1]["runtime.output_dir"] == str(tmp_path / "7")
        assert got.return_value[1]["job.num"] == 7
        assert got.return_value[3] == "1"
    else:
        assert repr(got._return_value) == repr(want._return_value)
    assert got.cfg is None and got.hydra_cfg is None  # the lean part: no config copies back
