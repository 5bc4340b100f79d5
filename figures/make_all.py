"""Make every figure of the paper's Section 5 (Figs. 10-15), Table 1, baselines, fields, wind.

Runs each script's ``make`` on every core (joblib's process workers: each figure is drawn
by one script alone, ~1 s of matplotlib) and prints the files written, in the scripts'
order; a script whose inputs are missing is reported and skipped, and the exit status is
then 1.
"""

from __future__ import annotations

import logging
import sys
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # `python figures/make_all.py`

from figures import (
    baselines,
    common,
    fields,
    fig10,
    fig11,
    fig12,
    fig13,
    fig14,
    fig15,
    table1,
    wind,
)

log = logging.getLogger("figures")

SCRIPTS = (fig10, fig11, fig12, fig13, fig14, fig15, table1, baselines, fields, wind)


REPO = Path(__file__).resolve().parents[1]


def make_one(name: str, results: Path, out: Path) -> tuple[common.FigureOutput | None, str]:
    """``figures.<name>.make(results, out)`` in this process (a worker's): its output, or
    None and why its inputs are missing."""
    import importlib

    if str(REPO) not in sys.path:  # a fresh worker: `python figures/make_all.py` set it here
        sys.path.insert(0, str(REPO))
    common.configure_logging()
    try:
        return importlib.import_module(f"figures.{name}").make(results, out), ""
    except FileNotFoundError as exc:
        return None, str(exc)


def main(argv: Sequence[str] | None = None) -> dict[str, common.FigureOutput]:
    """Run every script; return the outputs of those that ran, by script name."""
    from joblib import Parallel, delayed

    args = common.build_parser(__doc__).parse_args(argv)
    common.configure_logging()
    names = [script.__name__.rsplit(".", 1)[-1] for script in SCRIPTS]
    made = Parallel(n_jobs=-1)(delayed(make_one)(n, args.results, args.out) for n in names)
    outputs = {}
    for name, (output, why) in zip(names, made, strict=True):
        if output is None:
            log.error("%s skipped: %s", name, why)
            continue
        outputs[name] = output
        for path in output.files:
            print(path)
    return outputs


if __name__ == "__main__":
    sys.exit(0 if len(main()) == len(SCRIPTS) else 1)
