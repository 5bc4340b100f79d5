"""Issue 12, item 6: every map is north up, one convention (local x = north, y = east)."""

import numpy as np
import pytest
import shapely

import uavcover.cli as cli
import uavcover.plots as plots
from uavcover.params import Scenario


@pytest.fixture
def drawn(monkeypatch):
    """mission.png's figure as the command draws it, kept for inspection."""
    figures = []
    real = plots.mission_figure

    def keep(*args, **kwargs):
        figures.append(real(*args, **kwargs))
        return figures[-1]

    monkeypatch.setattr(plots, "mission_figure", keep)
    return figures


def test_mission_png_is_north_up(tmp_path, drawn):
    result = cli.fly(Scenario(max_steps=4), {"kind": "kinematic"})
    cli.write_outputs(result, tmp_path, plot=True)
    assert (tmp_path / "mission.png").stat().st_size > 10_000
    (fig,) = drawn
    frame = result.to_frame()
    for ax in fig.axes[:2]:
        assert "east" in ax.get_xlabel() and "north" in ax.get_ylabel()
        assert ax.get_aspect() == 1.0
    flown = [ln for ln in fig.axes[0].get_lines() if ln.get_label() == "flown"]
    assert len(flown) == 1
    assert np.asarray(flown[0].get_xdata(), float) == pytest.approx(frame["y_m"].to_numpy())
    assert np.asarray(flown[0].get_ydata(), float) == pytest.approx(frame["x_m"].to_numpy())
    exit_marker = [ln for ln in fig.axes[0].get_lines() if ln.get_label() == "exit"][0]
    # the paper's exit (x 10, y 783.36) is the square's south-east corner: right, bottom
    assert (exit_marker.get_xdata()[0], exit_marker.get_ydata()[0]) == pytest.approx((783.36, 10.0))


def test_one_swap_for_points_and_geometries():
    assert plots.to_map(1.0, 2.0) == (2.0, 1.0)  # (north, east) -> (east, north)
    tall = shapely.box(0.0, 0.0, 300.0, 100.0)  # 300 m north-south, 100 m east-west
    minx, miny, maxx, maxy = plots.geometry_to_map(tall).bounds
    assert (maxx - minx, maxy - miny) == (100.0, 300.0)  # drawn narrow and tall
    assert plots.geometry_to_map(None) is None
