"""Dubins paths: every word reaches the goal pose; the shortest is the shortest."""

import math

import numpy as np
import pytest

from uavcover.dubins import all_paths, end_pose, sample, shortest, to_point_length


@pytest.mark.parametrize("seed", range(5))
def test_every_word_ends_at_the_goal_pose(seed):
    rng = np.random.default_rng(seed)
    for _ in range(200):
        start = (*rng.uniform(-200, 200, 2), rng.uniform(-math.pi, math.pi))
        goal = (*rng.uniform(-200, 200, 2), rng.uniform(-math.pi, math.pi))
        radius = rng.uniform(5, 80)
        paths = all_paths(start, goal, radius)
        assert paths, "a Dubins path always exists"
        for path in paths:
            x, y, psi = end_pose(path.segments, start, radius)
            assert math.hypot(x - goal[0], y - goal[1]) < 1e-6
            assert abs(math.remainder(psi - goal[2], 2 * math.pi)) < 1e-6
        lengths = [p.length_m for p in paths]
        assert lengths[0] == min(lengths)


def test_straight_ahead_is_a_straight_line():
    path = shortest((0.0, 0.0, 0.0), (100.0, 0.0, 0.0), 20.0)
    assert path.length_m == pytest.approx(100.0)


def test_u_turn_at_twice_the_radius_is_a_half_circle():
    r = 30.0
    path = shortest((0.0, 0.0, 0.0), (0.0, 2 * r, math.pi), r)
    assert path.length_m == pytest.approx(math.pi * r)
    assert path.word.startswith("L")  # towards +y is omega > 0


def test_samples_are_at_the_turn_radius_and_step():
    path = shortest((0.0, 0.0, 0.0), (0.0, 80.0, math.pi), 25.0)
    x, y, _ = sample(path, step_m=0.5)
    steps = np.hypot(np.diff(x), np.diff(y))
    assert steps.max() <= 0.5 + 1e-9
    assert steps.sum() == pytest.approx(path.length_m, rel=1e-3)


def test_to_point_length_is_the_best_dubins_path_over_arrival_headings():
    rng = np.random.default_rng(7)
    for _ in range(100):
        pose = (0.0, 0.0, rng.uniform(-math.pi, math.pi))
        radius = rng.uniform(10, 50)
        ang, d = rng.uniform(-math.pi, math.pi), rng.uniform(4 * radius, 20 * radius)
        point = (d * math.cos(ang), d * math.sin(ang))
        best = min(
            all_paths(pose, (*point, h), radius)[0].length_m
            for h in np.linspace(-math.pi, math.pi, 361)
        )
        length = to_point_length(pose, point, radius)
        assert length <= best + 1e-9  # the grid of headings can only be longer
        assert length >= math.hypot(*point) - 1e-9  # never shorter than the straight line
        assert length == pytest.approx(best, rel=2e-3)


def test_to_point_length_straight_ahead_is_the_distance():
    assert to_point_length((0.0, 0.0, 0.0), (250.0, 0.0), 30.0) == pytest.approx(250.0)


@pytest.mark.parametrize("seed", range(3))
def test_many_pairs_at_once_price_as_one_at_a_time(seed):
    """``shortest_lengths`` (vectorised) gives ``shortest_segments``' turning and straight
    lengths, pair by pair, on random poses and on the lane turns a survey flies."""
    from uavcover.dubins import shortest_lengths, shortest_segments

    rng = np.random.default_rng(seed)
    n = 400
    starts = np.column_stack([rng.uniform(-300, 300, (n, 2)), rng.uniform(-7, 7, n)])
    goals = np.column_stack([rng.uniform(-300, 300, (n, 2)), rng.uniform(-7, 7, n)])
    starts[:20], goals[:20] = (0.0, 0.0, 0.0), (0.0, 98.0, math.pi)  # a U-turn between lanes
    goals[20:40] = (150.0, 0.0, 0.0)  # straight ahead for some
    starts[20:40] = (0.0, 0.0, 0.0)
    radius = rng.uniform(10, 80)
    turning, straight = shortest_lengths(starts, goals, radius)
    for i in range(n):
        word, lengths = shortest_segments(tuple(starts[i]), tuple(goals[i]), radius)
        turns = sum(v for k, v in zip(word, lengths, strict=True) if k != "S")
        assert turning[i] == pytest.approx(turns, abs=1e-9)
        assert straight[i] == pytest.approx(sum(lengths) - turns, abs=1e-9)
