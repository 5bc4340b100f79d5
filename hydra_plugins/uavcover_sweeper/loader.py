"""A config loader that composes a sweep's jobs the way Hydra does, at a fraction of the cost.

Every launcher (basic, joblib, submitit) gives each job its config through
``config_loader.load_sweep_config(master, overrides)``, a full compose: the defaults list,
every yaml merged, the schema. That costs ~0.15 s per job here, a third of a 6-DOF run, in
every worker, for every job, although the jobs of a sweep differ only in a few values.

``SweepConfigLoader`` composes each distinct set of the *other* overrides (config groups,
``hydra.*``, additions and deletions) once per process, in full, and gets a job's config by
applying its plain ``key=value`` overrides to a copy of that composition with Hydra's own
override code (the step Hydra's compose ends with), then filling in the job's override list
and ``override_dirname`` as Hydra does. The first job of each such set is composed both
ways and the two configs compared; if they differ in anything, that set is always composed
in full. So a job's config is Hydra's, or the loader does not take the shortcut.
"""

from __future__ import annotations

import copy
import sys
import types
from typing import Any

from hydra._internal.config_loader_impl import ConfigLoaderImpl, get_overrides_dirname
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import Override, OverrideType
from omegaconf import DictConfig, OmegaConf, open_dict

MEMO = "_uavcover_sweep_memo"
"""The name in ``sys.modules`` of this process's memo (``_memo``)."""


def _memo_work() -> dict[tuple, DictConfig]:
    """This process's working copy of each composition (``load_job_config``), in the memo's
    module object (``_memo``)."""
    _memo()
    memo = sys.modules[MEMO]
    if not hasattr(memo, "work"):
        memo.work = {}
    return memo.work


def _memo() -> tuple[dict[tuple, tuple[DictConfig, bool]], dict[str, Override]]:
    """This process's memo (each worker keeps its own): the composition of each set of other
    overrides with whether the shortcut reproduced Hydra's config for it, and the parsed
    overrides. It is kept in a module object of its own in ``sys.modules``, not in this
    module's globals: a worker of the joblib launcher receives Hydra's plugin registry with
    every job, and the plugin scan that follows loads this module again, which would empty a
    memo held here before every job."""
    memo = sys.modules.get(MEMO)
    if memo is None:
        memo = types.ModuleType(MEMO, "uavcover's sweeper: this process's compositions")
        memo.bases, memo.parsed = {}, {}
        sys.modules[MEMO] = memo
    return memo.bases, memo.parsed


class SweepConfigLoader(ConfigLoaderImpl):
    """Hydra's config loader with a memoised ``load_sweep_config`` (module docstring)."""

    def __init__(self, inner: ConfigLoaderImpl) -> None:  # noqa: D107 (the same loader, state and all)
        self.__dict__.update(inner.__dict__)

    def load_sweep_config(
        self, master_config: DictConfig, sweep_overrides: list[str]
    ) -> DictConfig:
        return self._load(master_config, sweep_overrides, shared=False)

    def load_job_config(self, master_config: DictConfig, sweep_overrides: list[str]) -> DictConfig:
        """``load_sweep_config``, for a process that runs its jobs one at a time and is done
        with a job's config before it asks for the next (``joblib_jobs``): the config
        returned is this process's working copy of the job's composition, its values set
        for this job (every job of a composition sets the same keys), not a copy of its own
        (a deep copy of the whole config, the Hydra node and all, cost ~7 ms a job)."""
        return self._load(master_config, sweep_overrides, shared=True)

    def _load(self, master_config: DictConfig, sweep_overrides: list[str], shared: bool):
        parsed = [self._parse(text) for text in sweep_overrides]
        plain = [self._is_plain(o) for o in parsed]
        others = tuple(o.input_line for o, p in zip(parsed, plain, strict=True) if not p)
        values = [o for o, p in zip(parsed, plain, strict=True) if p]
        key = (
            str(master_config.hydra.job.config_name),
            tuple(OmegaConf.to_container(master_config.hydra.overrides.hydra)),
            others,
            tuple(o.key_or_group for o in values),
        )
        bases, _ = _memo()
        if key not in bases:
            full = super().load_sweep_config(master_config, list(sweep_overrides))
            base = super().load_sweep_config(master_config, list(others))
            quick = self._apply(copy.deepcopy(base), master_config, parsed, values)
            same = OmegaConf.to_container(quick) == OmegaConf.to_container(full)
            bases[key] = (base, same)
            return full
        base, same = bases[key]
        if not same:
            return super().load_sweep_config(master_config, list(sweep_overrides))
        if not shared:
            return self._apply(copy.deepcopy(base), master_config, parsed, values)
        work = _memo_work()
        if key not in work:
            work[key] = copy.deepcopy(base)
        cfg = work[key]
        OmegaConf.set_readonly(cfg.hydra, False)  # as composed (the last job's set_config set it)
        return self._apply(cfg, master_config, parsed, values)

    def _parse(self, text: str) -> Override:
        _, parsed = _memo()
        if text not in parsed:
            (parsed[text],) = OverridesParser.create(config_loader=self).parse_overrides([text])
        return parsed[text]

    def _is_plain(self, o: Override) -> bool:
        """A plain value override of the app's config: ``key=value``, no group, no sweep."""
        return (
            o.type == OverrideType.CHANGE
            and o.package is None
            and not o.is_hydra_override()
            and not o.is_sweep_override()
            and not self.repository.group_exists(o.key_or_group)
        )

    @staticmethod
    def _apply(cfg: DictConfig, master: DictConfig, parsed: list[Override], values) -> Any:
        """``cfg`` (a copy of a composition) with the plain ``values`` applied and the job's
        override bookkeeping set as ``ConfigLoaderImpl._load_configuration_impl`` sets it,
        in place."""
        ConfigLoaderImpl._apply_overrides_to_config(values, cfg)
        app = [o for o in parsed if not o.is_hydra_override()]
        dirname = cfg.hydra.job.config.override_dirname
        with open_dict(cfg.hydra):
            cfg.hydra.overrides.task = [o.input_line for o in app]
            cfg.hydra.job.override_dirname = get_overrides_dirname(
                overrides=app,
                kv_sep=dirname.kv_sep,
                item_sep=dirname.item_sep,
                exclude_keys=dirname.exclude_keys,
            )
        OmegaConf.copy_cache(from_config=master, to_config=cfg)
        return cfg
