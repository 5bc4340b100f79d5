"""Progress on stderr: a bar with ETA (tqdm) for a sweep's jobs and for a long mission.

On a terminal both are tqdm bars. Elsewhere (a log file, a pipe, the tests) a sweep prints
one line per finished job instead, and a mission prints nothing: ``\\r`` updates make no
sense in a log.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable

from tqdm import tqdm

MISSION_DELAY_S = 3.0
"""A single mission shows its bar only once it has run this long."""


def _tty() -> bool:
    return bool(getattr(sys.stderr, "isatty", lambda: False)())


class SweepProgress:
    """Follows a sweep's rows from the launching process while the workers fly.

    ``rows_since(offset)`` returns the rows appended to the sweep's ``rows.jsonl`` after byte
    ``offset`` and the offset after them (``SweepState.rows_since``): a thread polls it and
    advances the bar (or prints a line) per new row, reading only what is new (a sweep of
    thousands of runs would otherwise re-read its whole table four times a second).
    """

    def __init__(
        self,
        name: str,
        total: int,
        rows_since: Callable[[int], tuple[list[dict], int]],
        poll_s=0.25,
    ):
        self.name, self.total, self.rows_since, self.poll_s = name, total, rows_since, poll_s
        self.started = time.time()
        self.seen = 0
        self.offset = 0
        self.failed = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self.bar = (
            tqdm(total=total, desc=f"[{name}]", unit="run", file=sys.stderr, dynamic_ncols=True)
            if _tty()
            else None
        )

    def __enter__(self) -> SweepProgress:
        print(f"[{self.name}] {self.total} runs", file=sys.stderr, flush=True)
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()
        self.update()
        if self.bar is not None:
            self.bar.close()

    def _run(self) -> None:
        while not self._stop.wait(self.poll_s):
            self.update()

    def update(self) -> None:
        rows, self.offset = self.rows_since(self.offset)
        first, self.seen = self.seen, self.seen + len(rows)
        for done, row in enumerate(rows, start=first + 1):
            self.failed += row.get("status") != "ok"
            if self.bar is not None:
                self.bar.set_postfix(failed=self.failed, refresh=False)
                self.bar.update(1)
                continue
            elapsed = time.time() - self.started
            eta = elapsed / done * max(self.total - done, 0)
            how = "cached" if row.get("cached") else row.get("status", "?")
            what = row.get("overrides") or f"tau={row.get('tau_s')}"
            print(
                f"[{self.name}] {done}/{self.total} runs done, {elapsed:.1f} s elapsed, "
                f"ETA {eta:.0f} s, {self.failed} failed ({what}: {how})",
                file=sys.stderr,
                flush=True,
            )


def mission_progress(scenario, delay_s: float = MISSION_DELAY_S):
    """A ``progress(t_s, energy_left_j)`` callback for ``run_mission`` that draws a bar of
    the budget spent (energy, or time under the time constraint) once the mission has run
    ``delay_s``, and its ``close()``; None when stderr is not a terminal."""
    if not _tty():
        return None
    st = scenario.settings
    budget = scenario.battery.usable_energy_j
    bar = tqdm(
        total=100,
        desc="mission",
        unit="% budget",
        file=sys.stderr,
        delay=delay_s,
        bar_format="{desc}: {percentage:3.0f}% of the budget |{bar}| {elapsed}<{remaining}",
    )

    def progress(t_s: float, energy_left_j: float) -> None:
        spent = 1.0 - energy_left_j / budget if budget > 0 else 1.0
        if st.constraint == "time" and st.duration_s > 0:
            spent = max(spent, t_s / st.duration_s)
        target = min(100.0, 100.0 * spent)
        if target > bar.n:
            bar.update(target - bar.n)

    progress.close = bar.close  # type: ignore[attr-defined]
    return progress
