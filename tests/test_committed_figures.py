"""`make figures` works from the committed results alone (a fresh clone has no run cache),
and the committed report is what those results say."""

import shutil
import subprocess
import sys

from conftest import REPO

sys.path.insert(0, str(REPO))

from experiments import report, reproduce  # noqa: E402
from figures import make_all  # noqa: E402


def committed_results(tmp_path):
    """A copy of results/ as a fresh clone has it: the files under version control only
    (the tables and exported paths; no run cache)."""
    out = tmp_path / "results"
    out.mkdir()
    tracked = subprocess.run(
        ["git", "ls-files", "results"], cwd=REPO, capture_output=True, text=True, check=True
    ).stdout.split()
    assert tracked, "results/ has no committed files"
    for name in tracked:
        shutil.copy2(REPO / name, out / (REPO / name).name)
    return out


def test_every_figure_draws_from_the_committed_results_alone(tmp_path):
    results = committed_results(tmp_path)
    outputs = make_all.main(["--results", str(results), "--out", str(tmp_path / "figures")])
    assert set(outputs) == {s.__name__.rsplit(".", 1)[-1] for s in make_all.SCRIPTS}
    text, _ = report.build(results, REPO / "figures")
    stamp, committed = (REPO / "docs" / "results.md").read_text().split("\n", 1)
    assert text == committed
    # its first line stamps its inputs as committed, so a cached reproduce leaves it alone
    assert stamp == reproduce.REPORT_STAMP.format(
        reproduce.report_inputs_digest(results, REPO / "figures")
    )
