"""trajectory.csv's writer: the text pandas' ``to_csv(float_format="%.6f")`` writes, byte for
byte, for the kinds of column a trajectory holds."""

import numpy as np
import pandas as pd

from uavcover.params import Scenario
from uavcover.planner import run_mission
from uavcover.result import CSV_FLOAT, write_csv


def pandas_text(frame: pd.DataFrame, path) -> str:
    frame.to_csv(path, index=False, float_format=CSV_FLOAT)
    return path.read_text()


def test_a_mission_trajectory_is_written_as_pandas_writes_it(tmp_path):
    frame = run_mission(Scenario()).to_frame()
    assert frame.isna().to_numpy().any()  # the start row has no command yet
    write_csv(frame, tmp_path / "ours.csv")
    assert (tmp_path / "ours.csv").read_text() == pandas_text(frame, tmp_path / "theirs.csv")


def test_nan_inf_signed_zero_ints_bools_and_a_quoted_header(tmp_path):
    frame = pd.DataFrame(
        {
            "a": [1.0, np.nan, np.inf, -0.0, 1e20, -np.inf, 1.23456789e-7],
            "n": [1, 2, 3, 4, 5, 6, -7],
            "flag": [True, False, True, True, False, False, True],
            'odd, "name"': [np.nan] * 7,
        }
    )
    write_csv(frame, tmp_path / "ours.csv")
    assert (tmp_path / "ours.csv").read_text() == pandas_text(frame, tmp_path / "theirs.csv")


def test_other_columns_fall_back_to_pandas(tmp_path):
    frame = pd.DataFrame({"x": [0.5, 1.5], "label": ["a", "b,c"]})
    write_csv(frame, tmp_path / "ours.csv")
    assert (tmp_path / "ours.csv").read_text() == pandas_text(frame, tmp_path / "theirs.csv")
