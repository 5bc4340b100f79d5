"""The sweep's progress line follows rows.jsonl incrementally: each row counted once, a row
being written counted when it is whole."""

from __future__ import annotations

import json

from uavcover.progress import SweepProgress
from uavcover.sweep import SweepState


def test_progress_counts_each_row_once_and_waits_for_a_partial_line(tmp_path, capsys):
    state = SweepState(tmp_path / "sweep")
    state.start({"experiment": "t", "jobs": 3})
    progress = SweepProgress("t", 3, state.rows_since)
    progress.update()
    assert progress.seen == 0
    state.append_row({"status": "ok", "overrides": "a=1"})
    progress.update()
    with open(state.rows_path, "a") as f:  # a second row, half written
        f.write(json.dumps({"status": "failed", "overrides": "a=2"})[:10])
    progress.update()
    assert progress.seen == 1 and progress.failed == 0
    with open(state.rows_path, "a") as f:
        f.write(json.dumps({"status": "failed", "overrides": "a=2"})[10:] + "\n")
    progress.update()
    progress.update()
    assert progress.seen == 2 and progress.failed == 1
    lines = [ln for ln in capsys.readouterr().err.splitlines() if "runs done" in ln]
    assert [ln.split()[1] for ln in lines] == ["1/3", "2/3"]
