"""The sweeper's config loader gives every job exactly the config Hydra's own loader gives."""

import sys

import pytest
from conftest import REPO
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from omegaconf import OmegaConf

from hydra_plugins.uavcover_sweeper import loader as fast_loader
from uavcover.cli import CONF_DIR
from uavcover.config import register_configs

sys.path.insert(0, str(REPO / "experiments"))


def _jobs(name: str, count: int = 10) -> list[list[str]]:
    """``count`` of the experiment's jobs, spread over its sweep."""
    from reproduce import sweep_jobs

    jobs = sweep_jobs(name, REPO / "results")
    return jobs[:: max(1, len(jobs) // count)]


@pytest.mark.parametrize(
    "experiment, extra",
    [
        ("fig13", []),  # a config group swept (cost) beside values (tau, scenario.index)
        ("fig12", ["turn_rates.set_rad_s=[-0.2,0.0,0.2]"]),  # a list value
        ("fields", ["hydra.sweep.dir=/tmp/elsewhere", "+mission.note=x"]),  # hydra.*, an add
    ],
)
def test_every_job_gets_hydras_config(experiment, extra):
    register_configs()
    bases, _ = fast_loader._memo()
    bases.clear()
    with initialize_config_dir(config_dir=CONF_DIR, version_base=None):
        hydra_loader = GlobalHydra.instance().config_loader()
        master = compose("config", overrides=[f"experiment={experiment}"], return_hydra_config=True)
        ours = fast_loader.SweepConfigLoader(hydra_loader)
        jobs = [job + extra for job in _jobs(experiment)]
        for job in jobs:
            try:
                want = OmegaConf.to_container(hydra_loader.load_sweep_config(master, job))
            except Exception as ex:  # a job Hydra refuses: ours refuses it the same way
                with pytest.raises(type(ex)):
                    ours.load_sweep_config(master, job)
                continue
            assert OmegaConf.to_container(ours.load_sweep_config(master, job)) == want, job
    # the shortcut was taken: its first job's config was Hydra's for every set of choices
    assert bases and all(same for _, same in bases.values())


def test_the_memo_outlives_a_reload_of_the_plugin():
    """A joblib worker receives Hydra's plugin registry with every job, and the plugin scan
    that follows loads the plugin's modules again: the memo must not live in them (it was
    emptied before every job, and each job composed its config twice)."""
    import importlib

    bases, parsed = fast_loader._memo()
    bases[("probe",)] = (None, True)
    reloaded = importlib.reload(fast_loader)
    assert reloaded._memo()[0] is bases and ("probe",) in bases
    del bases[("probe",)]
