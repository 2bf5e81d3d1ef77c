"""ObstacleMap: the distance transform equals brute-force distances to the occupied cell centres."""

from __future__ import annotations

import numpy as np
import pytest

from asvsim.planning.obstacle_map import ObstacleMap


def test_distance_equals_brute_force_to_cell_centres():
    rng = np.random.default_rng(1)
    pts = rng.uniform([-20, -30], [20, 30], size=(40, 2))
    om = ObstacleMap.from_points(pts, 0.7, bounds_n=(-25, 25, -35, 35))
    obstacles = om.obstacle_points()
    q = rng.uniform([-30, -40], [30, 40], size=(500, 2))  # some outside the grid
    snapped = om.snap(q)
    brute = np.hypot(*(snapped[:, None, :] - obstacles[None, :, :]).transpose(2, 0, 1)).min(axis=1)
    np.testing.assert_allclose(om.distance(q), brute, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(om.distance_xy(q[:, 0], q[:, 1]), brute, rtol=1e-12, atol=1e-12)
    # lookup error against the true point distance is bounded by half a cell diagonal
    true = np.hypot(*(q[:, None, :] - obstacles[None, :, :]).transpose(2, 0, 1)).min(axis=1)
    inside = np.all((q > [-25, -35]) & (q < [25, 35]), axis=1)
    assert np.all(np.abs(om.distance(q) - true)[inside] <= 0.7 / np.sqrt(2) + 1e-9)


def test_grid_layout_and_empty_map():
    om = ObstacleMap.from_points(np.array([[1.0, 2.0]]), 0.5, bounds_n=(0, 10, 0, 5))
    assert om.shape == (21, 11)
    assert om.occupied[2, 4]
    assert om.distance(np.array([1.0, 2.0])) == 0.0
    assert om.distance(np.array([4.0, 2.0])) == pytest.approx(3.0)
    empty = ObstacleMap.from_points(np.zeros((0, 2)), 1.0, bounds_n=(0, 10, 0, 10))
    assert np.all(np.isinf(empty.distance(np.array([[1.0, 1.0], [50.0, 50.0]]))))


def test_misses_are_ignored_and_bad_input_rejected():
    om = ObstacleMap.from_points(np.array([[1.0, 1.0], [np.inf, 0.0], [np.nan, 1.0]]), 1.0, margin_m=2.0)
    assert om.occupied.sum() == 1
    with pytest.raises(ValueError, match="resolution_m"):
        ObstacleMap.from_points(np.zeros((1, 2)), 0.0, margin_m=1.0)
    with pytest.raises(ValueError, match="occupied"):
        ObstacleMap(occupied=np.zeros(3, bool), origin_n=np.zeros(2), resolution_m=1.0)
