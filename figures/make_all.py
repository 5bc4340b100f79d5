"""Make every figure of the paper's Section 5 (Figs. 10-15), Table 1, baselines, fields, wind.

Runs each script's ``make`` in turn and prints the files written; a script whose inputs
are missing is reported and skipped, and the exit status is then 1.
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


def main(argv: Sequence[str] | None = None) -> dict[str, common.FigureOutput]:
    """Run every script; return the outputs of those that ran, by script name."""
    args = common.build_parser(__doc__).parse_args(argv)
    common.configure_logging()
    outputs = {}
    for script in SCRIPTS:
        name = script.__name__.rsplit(".", 1)[-1]
        try:
            outputs[name] = script.make(args.results, args.out)
        except FileNotFoundError as exc:
            log.error("%s skipped: %s", name, exc)
            continue
        for path in outputs[name].files:
            print(path)
    return outputs


if __name__ == "__main__":
    sys.exit(0 if len(main()) == len(SCRIPTS) else 1)
